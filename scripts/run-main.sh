#!/usr/bin/env bash
# run-main.sh - the main job: set up, build, and linearise the bundled Navion at its reference point.
# Usage: scripts/run-main.sh [extra aerolin linearize args, e.g. --format json]
# Progress (one line per setup step, and where the log is) goes to stderr; stdout is only the
# linearisation, so `scripts/run-main.sh --format json > navion.json` gives a clean document.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/scripts/setup.sh" "$here/build"
cd "$here"
echo "aerolin: build/aerolin linearize models/navion.aero --point reference${*:+ $*}" >&2
exec "$here/build/aerolin" linearize models/navion.aero --point reference "$@"
