#!/usr/bin/env bash
# make-doc-images.sh - the pictures of the docs (docs/img/*.png), made by the program itself from the Navion: a level-trim sweep over V = 100:250:10 ft/s, an elevator doublet, the modes at 176 ft/s.
# Usage: scripts/make-doc-images.sh [build-dir]     (default build/; needs gnuplot and a built aerolin)
# Rerun it after a change to the plots or the models; the lead commits the pictures it writes.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$here/build"}
aerolin="$build/aerolin"
if [ ! -x "$aerolin" ]; then
  echo "make-doc-images: no $aerolin (build first: scripts/setup.sh $build)" >&2
  exit 1
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/aerolin-doc-images.XXXXXX")
trap 'rm -rf "$work"' EXIT
export AEROLIN_CACHE_DIR="$work/cache"  # a fresh compile: the pictures depend on nothing cached
navion="$here/models/navion.aero"
img="$here/docs/img"
mkdir -p "$img"

"$aerolin" sweep "$navion" --trim level --grid V=100:250:10 -o "$work/navion_sweep.csv"
"$aerolin" plot "$work/navion_sweep.csv" -o "$img/navion_root_locus.png" --size 900x650 \
  --title "Navion, level trims at V = 100 to 250 ft/s: root locus of the tracked modes"
"$aerolin" plot "$work/navion_sweep.csv" --what wn -o "$img/navion_wn.png" --size 900x500
"$aerolin" plot "$work/navion_sweep.csv" --what zeta -o "$img/navion_zeta.png" --size 900x500

"$aerolin" simulate "$navion" --trim level --set V=176 --input de=doublet:amp=1deg,start=1,width=1 \
  --duration 10 --linear -o "$work/navion_doublet.csv"
"$aerolin" plot "$work/navion_doublet.csv" --y u,w,q,theta -o "$img/navion_doublet.png" --size 900x700 \
  --title "Navion at 176 ft/s, 1 deg elevator doublet: nonlinear (solid) and linear (dashed)"

"$aerolin" modes "$navion" --trim level --set V=176 --format csv -o "$work/navion_modes.csv"
"$aerolin" plot "$work/navion_modes.csv" -o "$img/navion_mode_shapes.png" --size 1140x840

for f in navion_root_locus navion_wn navion_zeta navion_doublet navion_mode_shapes; do
  echo "make-doc-images: wrote docs/img/$f.png" >&2
done
