#!/usr/bin/env bash
# run-fuzz.sh - build the libFuzzer harnesses (clang, ASan+UBSan) and run each for SECONDS; non-zero on any finding.
# Usage: scripts/run-fuzz.sh [SECONDS]     (default 60 per target; tests/fuzz/README.md)
# The corpus is gathered at run time from the tree (models/, tests/ and tests/fuzz/regressions/) into
# a scratch directory, so the tree is never modified; findings are kept in build-fuzz/findings/TARGET/.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
case "$seconds" in ''|*[!0-9]*) echo "usage: $0 [SECONDS]" >&2; exit 2 ;; esac
build="$here/build-fuzz"

"$here/scripts/setup.sh" --packages
CC=clang CXX=clang++ cmake -S "$here" -B "$build" -DAEROLIN_FUZZ=ON -DAEROLIN_SANITIZE=ON >/dev/null
log="$build/fuzz-build.log"
cmake --build "$build" -j"$(nproc)" --target fuzz >"$log" 2>&1 || { cat "$log"; exit 1; }

export LSAN_OPTIONS="suppressions=$here/tests/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
scratch=$(mktemp -d "${TMPDIR:-/tmp}/aerolin-fuzz.XXXXXX")
trap 'rm -rf "$scratch"' EXIT

# gather TARGET MAX_LEN PATTERN...: files of the tree matching a pattern, no larger than MAX_LEN
# (libFuzzer would cut them), plus the target's regression inputs of that size.
gather() {
  local target=$1 max=$2; shift 2
  mkdir -p "$scratch/$target"
  local f n=0
  while IFS= read -r -d '' f; do
    cp "$f" "$scratch/$target/$(printf '%04d' $n)-$(basename "$f")"
    n=$((n + 1))
  done < <(find "$here/models" "$here/tests" -path "$here/tests/fuzz/pending" -prune -o \
                -type f \( "$@" \) ! -name 'README*' -size -"$((max + 1))"c -print0 | sort -z)
}
gather model 16384 -name '*.aero' -o -path '*/regressions/model/*'
gather daveml 65536 -name '*.dml' -o -path '*/regressions/daveml/*'
gather csv 4096 -name '*.csv' -o -path '*/regressions/csv/*'

declare -A max_len=([model]=16384 [daveml]=65536 [csv]=4096)
failed=()
printf '%-8s %6s %12s %8s %6s  %s\n' target seeds executions exec/s cpu-s result
for t in model daveml csv; do
  findings="$build/findings/$t"   # this run's findings only: the last run's are replaced
  rm -rf "$findings"
  mkdir -p "$findings"
  seeds=$(find "$scratch/$t" -type f | wc -l)
  out="$build/fuzz-$t.log"
  rc=0
  # CPU seconds beside the wall-clock rate: on a loaded machine exec/s says little by itself.
  TIMEFORMAT='%U %S'
  # TMPDIR: the harnesses' scratch file lives in $scratch, removed even when a finding kills them.
  { time (cd "$scratch" && TMPDIR="$scratch" "$build/tests/fuzz/fuzz_$t" "$scratch/$t" -dict="$here/tests/fuzz/$t.dict" \
      -max_total_time="$seconds" -max_len="${max_len[$t]}" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$findings/" >"$out" 2>&1) ; } 2>"$scratch/cpu" || rc=$?
  cpu=$(awk '{ printf "%.0f", $1 + $2 }' "$scratch/cpu")
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$out" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$out" | tail -1)
  result=ok
  if [ "$rc" -ne 0 ] || [ -n "$(ls -A "$findings")" ]; then
    result="FINDING (exit $rc; log $out; inputs in $findings)"
    failed+=("$t")
  fi
  printf '%-8s %6s %12s %8s %6s  %s\n' "$t" "$seeds" "${runs:-?}" "${rate:-?}" "${cpu:-?}" "$result"
done

if [ ${#failed[@]} -gt 0 ]; then
  for t in "${failed[@]}"; do
    echo "---- fuzz_$t: the finding (tail of build-fuzz/fuzz-$t.log)"
    grep -n -m1 -E 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error|SUMMARY' "$build/fuzz-$t.log" || true
    tail -40 "$build/fuzz-$t.log"
  done
  echo "run-fuzz: findings in ${failed[*]}: add each input to tests/fuzz/regressions/TARGET/ once fixed (tests/fuzz/README.md)" >&2
  exit 1
fi
echo "run-fuzz: no finding in ${seconds}s per target"
