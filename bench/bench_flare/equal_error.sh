#!/usr/bin/env bash
# The raster renderer against the random one at equal error (docs/BENCHMARKS.md, "Equal error at
# 1920×1080"). Both render the same polynomials, so both are compared with the polynomials'
# converged image: the raster with no budget (every ghost at 128², 8 wavelengths, full-resolution
# film). Then, alternated REPEATS times so that the machine's load falls on all alike, the raster
# at each budget of BUDGETS and the random renderer at each sample count of SAMPLES: render wall
# seconds (polyflare's own "rays in" figure), the command's CPU seconds, and flarediff against
# the reference (relative L1 at 1 and 16 px, energy).
#   bench/bench_flare/equal_error.sh BUILD_DIR LENS OUT_DIR REPEATS [polyflare options]
# BUDGETS (default "3e6 1e6 3e5 1e5"), SAMPLES (default "65536 262144"); REF=0 keeps an existing
# reference.
set -euo pipefail
build=$1 lens=$2 out=$3 repeats=$4
shift 4
polyflare=$build/tools/polyflare/polyflare diff=$build/tools/polyflare/flarediff
budgets=${BUDGETS:-3e6 1e6 3e5 1e5} samples=${SAMPLES:-65536 262144}
mkdir -p "$out"
if [ "${REF:-1}" != 0 ] || [ ! -f "$out/ref.exr" ]; then
  /usr/bin/time -f "reference: %e s wall, %U s user" "$polyflare" "$lens" --no-png --no-check -q \
    --raster-budget 0 --coarse-film 0 --out "$out/ref.exr" "$@"
fi
run() { # tag, options...
  local tag=$1 line
  shift
  line=$( { /usr/bin/time -f "cpu %U %S" "$polyflare" "$lens" --no-png --no-check --out "$out/$tag.exr" "$@"; } 2>&1 |
    grep -E "rays in|^cpu" | tr '\n' ' ')
  echo "$tag $line" | sed -E 's/polyflare: ([0-9]+) paths, ([0-9]+) rays in ([0-9.]+) s.*cpu ([0-9.]+) ([0-9.]+)/render \3 s, \2 rays, cpu \4+\5 s/' \
    >> "$out/times.txt"
}
: > "$out/times.txt"
for ((r = 1; r <= repeats; ++r)); do
  for b in $budgets; do run "raster-$b" --raster-budget "$b" "$@"; done
  for n in $samples; do run "random-$n" --method random --samples "$n" "$@"; done
done
echo "| render | render s (wall) | command CPU s | rel. L1 1 px | rel. L1 16 px | energy |"
echo "|---|---|---|---|---|---|"
for tag in $(for b in $budgets; do echo "raster-$b"; done) $(for n in $samples; do echo "random-$n"; done); do
  walls=$(grep "^$tag " "$out/times.txt" | sed -E 's/.*render ([0-9.]+) s.*/\1/' | paste -sd, | sed 's/,/, /g')
  cpus=$(grep "^$tag " "$out/times.txt" | sed -E 's/.*cpu ([0-9.]+)\+([0-9.]+) s.*/\1 \2/' |
    awk '{ printf "%s%.1f", (NR > 1 ? ", " : ""), $1 + $2 }')
  d=$("$diff" "$out/$tag.exr" "$out/ref.exr")
  l1=$(echo "$d" | awk '/at  1 px/ { printf "%.2f %%", 100 * $NF }')
  l16=$(echo "$d" | awk '/at 16 px/ { printf "%.2f %%", 100 * $NF }')
  en=$(echo "$d" | awk '/energy ratio/ { print $NF }')
  echo "| $tag | $walls | $cpus | $l1 | $l16 | $en |"
done
