#!/usr/bin/env bash
# Rasterized vs random renders of one lens against a converged exact reference (docs/BENCHMARKS.md,
# "Rasterized ghosts"). The reference is exact tracing rasterized on a fine grid (REF_GRID cells,
# REF_LAMBDAS wavelengths: noise-free; its convergence is the ref-coarse line). The raster render
# uses GRID² cells and 8 wavelengths, i.e. 8 (GRID+1)² polynomial evaluations per ghost; the
# random renderer gets 10× and 1× that many. Two raster renders with different seeds must be
# identical (flarediff 0).
#   bench/bench_flare/raster_compare.sh BUILD_DIR LENS [OUT_DIR] [extra polyflare options]
set -euo pipefail
build=$1 lens=$2 out=${3:-out/raster-compare}
shift 2; [ $# -gt 0 ] && shift
grid=${GRID:-128} ref_grid=${REF_GRID:-256} ref_lambdas=${REF_LAMBDAS:-32}
polyflare=$build/tools/polyflare/polyflare diff=$build/tools/polyflare/flarediff
name=$(basename "$lens" .lens)
mkdir -p "$out"
evals=$((8 * (grid + 1) * (grid + 1)))
run() { # tag, options...
  local tag=$1; shift
  /usr/bin/time -f "$tag: %e s wall, %U s user" "$polyflare" "$lens" --no-png -q \
    --out "$out/$name-$tag.exr" --stats "$out/$name-$tag.csv" "$@"
}
run ref --reference --method raster --grid "$ref_grid" --raster-wavelengths "$ref_lambdas" "$@"
run ref-coarse --reference --method raster --grid $((ref_grid / 2)) --raster-wavelengths $((ref_lambdas / 2)) "$@"
run raster --method raster --grid "$grid" "$@"
run raster-seed2 --method raster --grid "$grid" --seed 2 "$@"
run random-10x --method random -n $((10 * evals)) "$@"
run random-1x --method random -n "$evals" "$@"
run random-10x-seed2 --method random -n $((10 * evals)) --seed 2 "$@"
echo "== $name: polynomial evaluations per ghost: raster $evals, random-10x $((10 * evals))"
for tag in ref-coarse raster random-10x random-1x; do
  echo "== $name: $tag vs reference"
  "$diff" "$out/$name-$tag.exr" "$out/$name-ref.exr"
done
echo "== $name: raster seed 2 vs seed 1 (identical: 0)"
"$diff" "$out/$name-raster-seed2.exr" "$out/$name-raster.exr"
echo "== $name: random-10x seed 2 vs seed 1 (its noise floor)"
"$diff" "$out/$name-random-10x-seed2.exr" "$out/$name-random-10x.exr"
echo "== $name: per-ghost flux vs reference (lux mm2): raster, random-10x, reference; |raster| > 1 % listed"
paste -d, "$out/$name-raster.csv" "$out/$name-random-10x.csv" "$out/$name-ref.csv" |
  awk -F, 'NR > 1 { r = $6; m = $18; e = $30; n++;
                    if (e > 0) { d = (r - e) / e; if (d < 0.01 && d > -0.01) ok++;
                      else printf "%-12s %10.4g %10.4g %10.4g  raster %+.2f %%  random %+.2f %%\n", $1, r, m, e,
                                  100 * d, 100 * (m - e) / e } }
                END { printf "%d of %d ghosts within 1 %% of the reference\n", ok, n }'
