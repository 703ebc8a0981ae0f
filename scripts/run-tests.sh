#!/usr/bin/env bash
# run-tests.sh - set up, build and run the whole test suite; with --sanitize, under ASan+UBSan.
# Usage: scripts/run-tests.sh [--sanitize]
# Setup prints one line per step on stderr (scripts/setup.sh; full output in BUILD/setup.log);
# then ctest's own report.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build="$here/build"
args=()
if [ "${1:-}" = "--sanitize" ]; then
  build="$here/build-sanitize"
  args=(-DAEROLIN_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug)
  # print_suppressions=0: tests compare stderr exactly, and LSan would append its summary of them.
  export LSAN_OPTIONS="suppressions=$here/tests/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
fi
AEROLIN_TEST_CLIENTS=1 "$here/scripts/setup.sh" "$build" "${args[@]}"
echo "aerolin: running the tests (ctest in ${build#"$PWD/"}/, $(nproc) jobs)" >&2
ctest --test-dir "$build" --output-on-failure -j"$(nproc)"
