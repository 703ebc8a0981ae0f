#!/usr/bin/env bash
# run-main.sh - the main job: set up, build, and linearise the bundled Navion at its reference point.
# Usage: scripts/run-main.sh [extra aerolin linearize args, e.g. --format json]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
AEROLIN_QUIET_BUILD=1 "$here/scripts/setup.sh" "$here/build"
cd "$here"
exec "$here/build/aerolin" linearize models/navion.aero --point reference "$@"
