#!/bin/sh
# The "error vs FLOPs per ray" table of docs/fitting.md: per lens, the image path's Taylor and
# dense minimax fits at degree 7 (and 9), and sparse fits (--fit-flops, terms chosen from every
# mirror-symmetric monomial to degree 11) at several budgets, all with the issue's measure
#   polyc fit LENS --degree 7 --paths image --fit-rays 20000
# One output file per run (stdout: the accuracy table; stderr: the progress lines).
#   bench/bench_fit/run_sparse.sh BUILD_DIR [OUT_DIR]     (e.g. build/release /tmp/fit-sparse)
# LENSES, BUDGETS, DEGREE, RAYS override the defaults below, DENSE=0 skips the dense fits; TIMING=D adds the exchange's cost
# before/after (dense degree D, every output refitted each round vs only those over tolerance).
set -eu
build=${1:?usage: run_sparse.sh BUILD_DIR [OUT_DIR]}
out=${2:-fit-sparse}
root=$(cd "$(dirname "$0")/../.." && pwd)
polyc="$build/tools/polyc/polyc"
lenses=${LENSES:-"wideangle double-gauss-angenieux brendel-tessar"}
budgets=${BUDGETS-"1211 1800 2422"}
degree=${DEGREE:-11}
rays=${RAYS:-20000}
mkdir -p "$out"
run() { # name, lens, Taylor degree, then polyc fit options
  name=$1 lens=$2 taylor=$3
  shift 3
  echo "== $name" >&2
  "$polyc" fit "$root/lenses/$lens.lens" --degree "$taylor" --paths image --fit-rays "$rays" "$@" \
    > "$out/$name.txt" 2> "$out/$name.log"
  sed -n 3p "$out/$name.txt" >&2
}
for lens in $lenses; do
  for b in $budgets; do
    run "$lens-sparse$degree-$b" "$lens" 7 --fit-flops "$b" --fit-degree "$degree"
  done
  [ "${DENSE:-1}" = 0 ] || run "$lens-dense7" "$lens" 7
done
if [ "${TIMING:-0}" != 0 ]; then
  for lens in $lenses; do
    run "$lens-dense$TIMING-refit-all" "$lens" "$TIMING" --fit-refit-all --fit-progress
    run "$lens-dense$TIMING" "$lens" "$TIMING" --fit-progress
  done
fi
