#!/usr/bin/env bash
# The example flare images of docs/flare.md (docs/images/flare-*.png, 768 px wide to keep the
# repository small), from the bundled lenses.
#   bench/bench_flare/render_examples.sh BUILD_DIR [OUT_DIR]   (EXRs go to OUT_DIR, default out/)
set -euo pipefail
build=$1 out=${2:-out}
polyflare=$build/tools/polyflare/polyflare
mkdir -p "$out" docs/images
render() { # name, lens, options...
  local name=$1 lens=$2; shift 2
  "$polyflare" "$lens" --out "$out/$name.exr" --png "docs/images/$name.png" "$@"
}
# Rasterized ghosts (the default), the light's image with the iris's starburst, the preview
# exposed relative to the light.
# Tessar stopped down with a 6-blade iris: its ghosts show the hexagon (bent by distortion).
# Degree 3, raised per ghost where exact tracing says it is off (--max-degree, docs/flare.md).
render flare-tessar lenses/brendel-tessar.lens --light-dir 0.12,0.07 --blades 6 \
  --iris-radius 8 --width 768 --max-degree 9
# Canon 70-200 mm zoom, wide open at the short end: 528 ghosts along the line through the centre.
render flare-canon-zoom lenses/canon-zoom.lens --light-dir 0.05,0.03 --width 768 --blades 7 --grid 48 \
  --max-refine 1 --exposure -4
# The 42-surface Canon anamorphic, 820 ghosts, square frame (its sensor plane is a virtual
# image plane as transcribed: a demonstration of the ghost count, not a photograph).
render flare-canon-anamorphic lenses/canon-anamorphic-42.lens --light-dir 0.05,0.03 \
  --width 480 --height 480 --grid 32 --max-refine 1 --no-direct --exposure -4.5
# Degree 3 vs per-ghost degrees vs exact tracing on the tessar scene above (1M samples each;
# docs/images/flare-tessar-degrees.png, composed with Python's PIL when it is installed).
for tag in d3:"" auto:"--max-degree 9" ref:"--reference"; do
  # shellcheck disable=SC2086
  "$polyflare" lenses/brendel-tessar.lens --light-dir 0.12,0.07 --blades 6 --iris-radius 8 \
    --method random --samples 1000000 --width 768 -q --out "$out/tessar-${tag%%:*}.exr" ${tag#*:}
done
for tag in d3 auto; do
  "$build/tools/polyflare/flarediff" "$out/tessar-$tag.exr" "$out/tessar-ref.exr" | tail -1
done
python3 - "$out" <<'PY' || echo "(no PIL: the three renders are in $out/tessar-{d3,auto,ref}.png)"
import sys
from PIL import Image, ImageDraw
out = sys.argv[1]
tiles = [Image.open(f"{out}/tessar-{t}.png").convert("RGB") for t in ("d3", "auto", "ref")]
tiles = [t.resize((t.width // 2, t.height // 2), Image.LANCZOS) for t in tiles]
w, h = tiles[0].size
sheet = Image.new("RGB", (3 * w + 8, h + 22), (255, 255, 255))
draw = ImageDraw.Draw(sheet)
for i, (t, label) in enumerate(zip(tiles, ["degree 3 (Taylor)", "degree 3..9 per ghost", "exact tracing (--reference)"])):
    sheet.paste(t, (i * (w + 4), 22))
    draw.text((i * (w + 4) + 4, 5), label, fill=(0, 0, 0))
sheet.save("docs/images/flare-tessar-degrees.png", optimize=True)
PY
# Raster vs random vs exact (the EXRs of bench/bench_flare/raster_compare.sh on the tessar
# scene, RC_DIR, default out/raster-compare): docs/images/flare-tessar-raster.png.
rc=${RC_DIR:-out/raster-compare}
if [ -f "$rc/brendel-tessar-ref.exr" ]; then
  for tag in raster random-10x ref; do
    "$build/tools/polyflare/flarepng" "$rc/brendel-tessar-$tag.exr" "$out/sheet-$tag.png"
  done
  python3 - "$out" <<'PY' || echo "(no PIL: the three previews are in $out/sheet-*.png)"
import sys
from PIL import Image, ImageDraw
out = sys.argv[1]
tags = ("raster", "random-10x", "ref")
labels = ["raster, 128^2 grid, 8 wavelengths", "random, 10x the evaluations", "exact tracing (raster 256^2, 32 wl)"]
tiles = [Image.open(f"{out}/sheet-{t}.png").convert("RGB") for t in tags]
tiles = [t.resize((t.width * 3 // 8, t.height * 3 // 8), Image.LANCZOS) for t in tiles]
w, h = tiles[0].size
sheet = Image.new("RGB", (3 * w + 8, h + 22), (255, 255, 255))
draw = ImageDraw.Draw(sheet)
for i, (t, label) in enumerate(zip(tiles, labels)):
    sheet.paste(t, (i * (w + 4), 22))
    draw.text((i * (w + 4) + 4, 5), label, fill=(0, 0, 0))
sheet.save("docs/images/flare-tessar-raster.png", optimize=True)
PY
fi
# The tessar scene above uncoated (as the lens file), single-coated (MgF2 quarter wave at 550 nm
# on every air-glass surface) and multi-coated (three layers), one exposure:
# docs/images/flare-tessar-coatings.png.
for c in none quarter_wave@550nm multi; do
  "$polyflare" lenses/brendel-tessar.lens --light-dir 0.12,0.07 --blades 6 --iris-radius 8 --width 512 --starburst-scale 0.5 -q \
    --coating "$c" --out "$out/tessar-coating-${c%%@*}.exr" --png "$out/tessar-coating-${c%%@*}.png"
done
python3 - "$out" <<'PY' || echo "(no PIL: the three previews are in $out/tessar-coating-*.png)"
import sys
from PIL import Image, ImageDraw
out = sys.argv[1]
names = [("none", "uncoated"), ("quarter_wave", "--coating quarter_wave@550nm"), ("multi", "--coating multi")]
tiles = [Image.open(f"{out}/tessar-coating-{n}.png").convert("RGB") for n, _ in names]
tiles = [t.resize((t.width * 3 // 4, t.height * 3 // 4), Image.LANCZOS) for t in tiles]
w, h = tiles[0].size
sheet = Image.new("RGB", (3 * w + 8, h + 22), (255, 255, 255))
draw = ImageDraw.Draw(sheet)
for i, (t, (_, label)) in enumerate(zip(tiles, names)):
    sheet.paste(t, (i * (w + 4), 22))
    draw.text((i * (w + 4) + 4, 5), label, fill=(0, 0, 0))
sheet.save("docs/images/flare-tessar-coatings.png", optimize=True)
PY
# Fake flare (the paper's Fig. 10): random ghosts from the Fig. 7 term groups on the tessar's film
# with its light and starburst, seeds 7 and 11: docs/images/flare-fake.png.
for seed in 7 11; do
  "$polyflare" lenses/brendel-tessar.lens --fake "$seed" --width 768 --light-dir 0.06,0.035 --blades 6 \
    --iris-radius 8 --raster-wavelengths 16 -q --out "$out/fake$seed.exr" --png "$out/fake$seed.png"
done
python3 - "$out" <<'PY' || echo "(no PIL: the two renders are in $out/fake{7,11}.png)"
import sys
from PIL import Image, ImageDraw
out = sys.argv[1]
tiles = [Image.open(f"{out}/fake{s}.png").convert("RGB") for s in (7, 11)]
tiles = [t.resize((t.width * 2 // 3, t.height * 2 // 3), Image.LANCZOS) for t in tiles]
w, h = tiles[0].size
sheet = Image.new("RGB", (2 * w + 4, h + 22), (255, 255, 255))
draw = ImageDraw.Draw(sheet)
for i, (t, label) in enumerate(zip(tiles, ["--fake 7", "--fake 11"])):
    sheet.paste(t, (i * (w + 4), 22))
    draw.text((i * (w + 4) + 4, 5), label, fill=(0, 0, 0))
sheet.save("docs/images/flare-fake.png", optimize=True)
PY
