#!/usr/bin/env bash
# The raster's default cell budget against no budget (docs/BENCHMARKS.md, "Raster budget"): wall and
# user time of the default render of each lens with the default --raster-budget and with
# --raster-budget 0 (every ghost at --grid 128), and flarediff between the two (the tessar is under
# the budget: identical).
#   bench/bench_flare/raster_budget.sh BUILD_DIR [OUT_DIR] [LENS...]
set -euo pipefail
build=$1 out=${2:-out/raster-budget}
shift; [ $# -gt 0 ] && shift
lenses=("$@"); [ ${#lenses[@]} -gt 0 ] || lenses=(lenses/brendel-tessar.lens lenses/canon-anamorphic.lens)
polyflare=$build/tools/polyflare/polyflare diff=$build/tools/polyflare/flarediff
mkdir -p "$out"
for lens in "${lenses[@]}"; do
  name=$(basename "$lens" .lens)
  for budget in default 0; do
    opt=(); [ "$budget" = default ] || opt=(--raster-budget "$budget")
    /usr/bin/time -f "$name budget $budget: %e s wall, %U s user" "$polyflare" "$lens" --no-png \
      --out "$out/$name-$budget.exr" --stats "$out/$name-$budget.csv" "${opt[@]}" 2>&1 |
      grep -E "rays in|raster grids|wall"
  done
  echo "== $name: default budget vs no budget"
  "$diff" "$out/$name-default.exr" "$out/$name-0.exr"
done
