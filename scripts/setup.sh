#!/usr/bin/env bash
# setup.sh - install the Debian packages aerolin needs (only those missing), then configure and build.
# Usage: scripts/setup.sh [build-dir] [extra cmake args...]
#        scripts/setup.sh --packages     (only install the packages; scripts/run-fuzz.sh builds its own way)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$here/build"}
shift || true

packages=(build-essential cmake pkg-config libginac-dev liblapacke-dev libopenblas-dev
          nettle-dev libxml2-dev clang python3
          libclang-rt-14-dev)  # libFuzzer for clang 14, tests/fuzz (scripts/run-fuzz.sh)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq "${missing[@]}"
fi
[ "$build" = "--packages" ] && exit 0

cmake -S "$here" -B "$build" "$@" >/dev/null
if [ -n "${AEROLIN_QUIET_BUILD:-}" ]; then
  # The main job shows its result, not the build; the build log appears only if the build fails.
  log="$build/build.log"
  cmake --build "$build" -j"$(nproc)" >"$log" 2>&1 || { cat "$log"; exit 1; }
else
  cmake --build "$build" -j"$(nproc)"
fi
