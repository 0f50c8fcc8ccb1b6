#!/bin/bash
# Compile time and CPU time of `polyc compile` with the default `--measure auto`, two polyc builds
# side by side (alternating runs), on the 10-surface 1200 mm telephoto of the tests and the tessar;
# then the telephoto with --measure none / image / all (docs/BENCHMARKS.md, docs/fitting.md):
#   bench/measure_budget.sh OLD_POLYC NEW_POLYC [RUNS]
set -eu
old=${1:?usage: measure_budget.sh OLD_POLYC NEW_POLYC [RUNS]}
new=${2:?usage: measure_budget.sh OLD_POLYC NEW_POLYC [RUNS]}
runs=${3:-3}
cd "$(dirname "$0")/.."
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
tele=tests/golden/fit/Inputs/telephoto-1200.lens
for lens in $tele lenses/brendel-tessar.lens; do
  for run in $(seq "$runs"); do
    for b in old new; do
      polyc=$old; [ $b = new ] && polyc=$new
      /usr/bin/time -f "$b $(basename $lens) run $run: wall %e s, user %U s" "$polyc" compile $lens -o $out/$b.so -q
    done
  done
done
for m in none image all; do
  for b in old new; do
    polyc=$old; [ $b = new ] && polyc=$new
    /usr/bin/time -f "$b $(basename $tele) --measure $m: wall %e s, user %U s" "$polyc" compile $tele --measure $m -o $out/$b.so -q
  done
done
