#!/bin/sh
# The fisheye and wide-angle table of docs/fitting.md ("Coordinates for wide fields"): the image
# path's minimax fit over its whole plausible domain per parameterization (entrance pupil or stop
# plane for the positions; direction cosines or a field-angle map for the directions), and field
# rings on the best; one bench_fit call per line, its output in OUT_DIR.
#   bench/bench_fit/run_fisheye_tables.sh BUILD_DIR [OUT_DIR]      (e.g. build/release, /tmp/fisheye)
# RAYS / POOL / TEST change the sample sizes (defaults below: about 40 min on 2 busy cores).
set -eu
build=${1:?usage: run_fisheye_tables.sh BUILD_DIR [OUT_DIR]}
out=${2:-fisheye-tables}
root=$(cd "$(dirname "$0")/../.." && pwd)
bench="$build/bench/bench_fit/bench_fit"
rays=${RAYS:-20000}
pool=${POOL:-100000}
test=${TEST:-50000}
mkdir -p "$out"
run() { # name, then bench_fit arguments
  name=$1
  shift
  echo "== $name" >&2
  nice -n 10 "$bench" --train "$rays" --test "$test" --pool "$pool" --rounds 4 --threads 2 --norms minimax "$@" \
    > "$out/$name.txt"
}
lens() { echo "$root/lenses/$1.lens"; }
# fisheye-ii: every combination at degree 7 (today's dense fit: pupil, cosines), degree 5 on the stop.
for m in cosines equidistant stereographic equisolid; do
  run "fisheye-ii-pupil-$m" --lens "$(lens fisheye-ii)" --field-map "$m" --degrees 7
  run "fisheye-ii-stop-$m" --lens "$(lens fisheye-ii)" --parameterization stop --field-map "$m" --degrees 5,7
done
run fisheye-ii-stop-equisolid-rings --lens "$(lens fisheye-ii)" --parameterization stop --field-map equisolid \
  --degrees 5 --pieces 3 --split field
# The other fisheyes and the wide-angle lenses: today's inputs against the stop plane with a field map.
for l in fisheye fisheye-iii fisheye-aspherical wideangle; do
  run "$l-pupil-cosines" --lens "$(lens $l)" --degrees 5,7
  run "$l-stop-equisolid" --lens "$(lens $l)" --parameterization stop --field-map equisolid --degrees 5,7
  run "$l-stop-stereographic" --lens "$(lens $l)" --parameterization stop --field-map stereographic --degrees 5,7
done
grep -h -v '^#' "$out"/*.txt
