#!/usr/bin/env bash
# Polynomial vs exact-tracing flare renders of one lens (same scene, same seed): degree 3, degree 5,
# and degree 3 with per-ghost degrees up to MAX_DEGREE (--max-degree, default 9); the noise floor
# (the polynomial render with another seed), and energy vs sample count (N vs 2N). Prints the
# flarediff figures that docs/BENCHMARKS.md (flare section) records.
#   bench/bench_flare/compare.sh BUILD_DIR LENS SAMPLES [OUT_DIR] [extra polyflare options]
set -euo pipefail
build=$1 lens=$2 n=$3 out=${4:-out/flare-compare}
shift 3; [ $# -gt 0 ] && shift
polyflare=$build/tools/polyflare/polyflare diff=$build/tools/polyflare/flarediff
name=$(basename "$lens" .lens)
mkdir -p "$out"
run() { # tag, options...
  local tag=$1; shift
  /usr/bin/time -f "$tag: %e s wall, %U s user" "$polyflare" "$lens" -n "$n" --no-png -q \
    --out "$out/$name-$tag.exr" --stats "$out/$name-$tag.csv" "$@"
}
run ref --reference "$@"
run d3 -d 3 "$@"
run d5 -d 5 "$@"
run auto -d 3 --max-degree "${MAX_DEGREE:-9}" "$@"
run d3-seed2 -d 3 --seed 2 "$@"
"$polyflare" "$lens" -n $((2 * n)) --no-png -q --out "$out/$name-d3-2n.exr" "$@"
for tag in d3 d5 auto d3-seed2; do
  echo "== $name: $tag vs reference"
  "$diff" "$out/$name-$tag.exr" "$out/$name-ref.exr"
done
echo "== $name: d3 seed 2 vs d3 seed 1 (noise floor)"
"$diff" "$out/$name-d3-seed2.exr" "$out/$name-d3.exr"
echo "== $name: d3 with 2N samples vs N (energy vs sample count)"
"$diff" "$out/$name-d3-2n.exr" "$out/$name-d3.exr"
echo "== $name: per-path flux (lux mm2): d3, d5, per-ghost degree, reference; paths > 5 % off at d3"
paste -d, "$out/$name-d3.csv" "$out/$name-d5.csv" "$out/$name-auto.csv" "$out/$name-ref.csv" |
  awk -F, 'NR > 1 { d3 = $6; d5 = $18; auto = $30; ref = $42;
                    rel = ref > 0 ? (d3 - ref) / ref : 0; rel_auto = ref > 0 ? (auto - ref) / ref : 0;
                    if (rel > 0.05 || rel < -0.05)
                      printf "%-12s %10.4g %10.4g %10.4g %10.4g  %+.1f %% %+.1f %%\n", $1, d3, d5, auto, ref,
                             100 * rel, 100 * rel_auto }'
