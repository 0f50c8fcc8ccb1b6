#!/usr/bin/env bash
# Speed at equal error, in one run: the rasterized renderer (GRID² cells, 8 wavelengths) against
# the random renderer at growing sample counts, all at 1920×1080, errors against a converged
# render of the same polynomials (raster, REF_GRID² cells, 16 wavelengths), so that only the
# renderers' own error (noise, discretization) is compared. docs/BENCHMARKS.md, "Rasterized ghosts".
#   bench/bench_flare/raster_speed.sh BUILD_DIR LENS [OUT_DIR] [extra polyflare options]
set -euo pipefail
build=$1 lens=$2 out=${3:-out/raster-speed}
shift 2; [ $# -gt 0 ] && shift
grid=${GRID:-128} ref_grid=${REF_GRID:-384} samples=${SAMPLES:-65536 262144 1048576}
polyflare=$build/tools/polyflare/polyflare diff=$build/tools/polyflare/flarediff
name=$(basename "$lens" .lens)
mkdir -p "$out"
common=(--width 1920 --height 1080 --no-direct --no-png)
"$polyflare" "$lens" "${common[@]}" -q --method raster --grid "$ref_grid" --raster-wavelengths 16 \
  --out "$out/$name-ref.exr" "$@"
"$polyflare" "$lens" "${common[@]}" --method raster --grid "$grid" --out "$out/$name-raster.exr" "$@" 2>&1 |
  grep "paths,"
"$diff" "$out/$name-raster.exr" "$out/$name-ref.exr" --bin 1 8 | sed "s/^/  raster $grid: /"
for n in $samples; do
  "$polyflare" "$lens" "${common[@]}" --method random -n "$n" --out "$out/$name-random-$n.exr" "$@" 2>&1 |
    grep "paths,"
  "$diff" "$out/$name-random-$n.exr" "$out/$name-ref.exr" --bin 1 8 | sed "s/^/  random $n: /"
done
