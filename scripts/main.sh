#!/usr/bin/env bash
# README command 1: install what is missing, build, mesh the Brodmann atlas, render it.
#   out/brodmann.vtm   one closed smoothed mesh per Brodmann area
#   out/brodmann.json  statistics (times, cure loops, per-material volumes and quality)
#   out/brodmann.png   rendering (pvbatch under xvfb-run)
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
./scripts/build.sh
mkdir -p out
build/bin/mmmesh "${@}" /usr/share/mricron/templates/brodmann.nii.gz out/brodmann.vtm \
  --stats out/brodmann.json --write-labels out/brodmann-cured.vti
xvfb-run -a -s '-screen 0 1280x1024x24' pvbatch --force-offscreen-rendering \
  scripts/render.py out/brodmann.vtm out/brodmann.png
echo "wrote out/brodmann.vtm, out/brodmann.json, out/brodmann.png"
