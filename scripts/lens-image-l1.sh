#!/bin/sh
# The polynomial image against the --reference image (exact inverse), relative L1 in 8x8 pixel
# bins, with the noise floor of two reference seeds (docs/camera.md, "Images through a lens").
# LENS ZOOM FOCUS [OPTIONS] per line (OPTIONS: added to every render, e.g. the fisheye's fit and
# window); about 12 minutes on 2 cores.
set -eu
P=${POLYC:-build/release/tools/polyc/polyc}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
while read -r lens zoom focus extra; do
  common="lenses/$lens --zoom $zoom --focus $focus --distance $focus --scene checkerboard:12 --width 96 --spp 16 --no-png $extra"
  "$P" image $common --reference --seed 1 -o "$T/r1.exr" 2>/dev/null
  noise=$("$P" image $common --reference --seed 2 -o "$T/r2.exr" --compare "$T/r1.exr" 2>/dev/null | sed 's/.*: //')
  same=$("$P" image $common --seed 1 -o "$T/p1.exr" --compare "$T/r1.exr" 2>/dev/null | sed 's/.*: //')
  across=$("$P" image $common --seed 1 -o "$T/p1.exr" --compare "$T/r2.exr" 2>/dev/null | sed 's/.*: //')
  echo "$lens zoom $zoom at $focus $extra: noise floor (ref seed 2 vs 1) $noise, polynomial vs ref other seed $across, same seed $same"
done <<LENSES
brendel-tessar.lens 0 2m
double-gauss.lens 0 2m
canon-zoom.lens 2 1.5m
tessar-anamorphic.lens 0 2m
fisheye-ii.lens 0 1m --fit lsq --scene-width 8m
LENSES
