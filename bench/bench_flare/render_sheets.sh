#!/usr/bin/env bash
# The comparison sheets of docs/flare.md: each bundled example lens uncoated and multi-coated
# (--coating multi: ghosts' reflectances from the coatings at render time), each beside exact
# tracing (--reference) of the same scene, rasterized, with the light's starburst:
# docs/images/flare-{tessar,canon-zoom,canon-anamorphic}-sheet.png (4 tiles, 384 px wide; the
# starburst scaled to the width as at 1024 px).
#   bench/bench_flare/render_sheets.sh BUILD_DIR [OUT_DIR] [LENS_TAG...]   (tags: tessar canon-zoom canon-anamorphic)
set -euo pipefail
build=$1 out=${2:-out/sheets}
shift; [ $# -gt 0 ] && shift
tags=${*:-tessar canon-zoom canon-anamorphic}
polyflare=$build/tools/polyflare/polyflare diff=$build/tools/polyflare/flarediff
mkdir -p "$out" docs/images
for tag in $tags; do
  case $tag in
  # lens, scene options, preview exposure uncoated, coated (stops; coated ghosts are ~100x dimmer)
  tessar) lens=lenses/brendel-tessar.lens scene="--light-dir 0.12,0.07 --blades 6 --iris-radius 8" ev=(0 2) ;;
  canon-zoom) lens=lenses/canon-zoom.lens scene="--light-dir 0.05,0.03 --blades 7" ev=(-4 0) ;;
  # The anamorphic as transcribed forms a virtual image: its "direct image" is a huge defocused
  # blob that degree 3 does not follow; its ghosts alone, as in docs/images/flare-canon-anamorphic.png.
  canon-anamorphic) lens=lenses/canon-anamorphic-42.lens scene="--light-dir 0.05,0.03 --height 384 --no-direct" ev=(-4.5 -1) ;;
  *) echo "unknown lens tag $tag" >&2; exit 2 ;;
  esac
  for coat in none multi; do
    e=${ev[0]}; [ "$coat" = multi ] && e=${ev[1]}
    for how in poly exact; do
      ref=(); [ "$how" = exact ] && ref=(--reference)
      # shellcheck disable=SC2086
      /usr/bin/time -f "$tag $coat $how: %e s wall" "$polyflare" "$lens" $scene --width 384 --starburst-scale 0.375 --raster-budget 1e6 \
        --coating "$coat" --exposure "$e" -q "${ref[@]}" --out "$out/$tag-$coat-$how.exr" --png "$out/$tag-$coat-$how.png"
    done
    "$diff" "$out/$tag-$coat-poly.exr" "$out/$tag-$coat-exact.exr" | tail -1 | sed "s/^/  $tag $coat poly vs exact: /"
  done
  python3 - "$out" "$tag" <<'PY' || echo "(no PIL: the four previews are in $out/$tag-*.png)"
import sys
from PIL import Image, ImageDraw
out, tag = sys.argv[1:3]
cells = [("none", "poly", "uncoated, polynomials"), ("none", "exact", "uncoated, exact tracing"),
         ("multi", "poly", "--coating multi, polynomials"), ("multi", "exact", "--coating multi, exact tracing")]
tiles = [Image.open(f"{out}/{tag}-{c}-{h}.png").convert("RGB") for c, h, _ in cells]
w, h = tiles[0].size
sheet = Image.new("RGB", (4 * w + 12, h + 22), (255, 255, 255))
draw = ImageDraw.Draw(sheet)
for i, (t, (_, _, label)) in enumerate(zip(tiles, cells)):
    sheet.paste(t, (i * (w + 4), 22))
    draw.text((i * (w + 4) + 4, 5), label, fill=(0, 0, 0))
sheet.save(f"docs/images/flare-{tag}-sheet.png", optimize=True)
PY
done
