#!/usr/bin/env bash
# Renders the caustic figures of docs/caustics.md: the NT49-291 caustic (paper Fig. 1) with
# Jacobian footprints and with one pixel per ray, the same through the exact tracer, and the
# biconvex lens's side view at degree 1 / 3 / exact (paper Fig. 8). EXRs go to OUT (default
# build/caustics), the PNG previews to docs/images/.
# usage: scripts/render-caustics.sh [POLYC] [OUT]
set -euo pipefail
cd "$(dirname "$0")/.."
polyc=${1:-build/release/tools/polyc/polyc}
out=${2:-build/caustics}
mkdir -p "$out" docs/images
beam=(lenses/edmund-nt49-291.lens --degree 11 --radius 15 --plane -1.5 --angle 4 --wavelengths 16 --pixels 512)
"$polyc" caustic "${beam[@]}" --rays 400 -o "$out/caustic-nt49-291.exr" --png docs/images/caustic-nt49-291.png
"$polyc" caustic "${beam[@]}" --rays 400 --exact -o "$out/caustic-nt49-291-exact.exr" \
  --png docs/images/caustic-nt49-291-exact.png
"$polyc" caustic "${beam[@]}" --rays 120 -o "$out/caustic-nt49-291-120.exr" --png docs/images/caustic-nt49-291-120.png
"$polyc" caustic "${beam[@]}" --rays 120 --filter point -o "$out/caustic-nt49-291-120-point.exr" \
  --png docs/images/caustic-nt49-291-120-point.png
"$polyc" caustic lenses/biconvex-100.lens --side-view 84:98 --side-half 2.5 --pixels 800 \
  -o "$out/biconvex-waist.exr" --png docs/images/biconvex-waist.png | tee "$out/biconvex-waist.txt"
