#!/bin/sh
# The error-vs-FLOPs table of docs/fitting.md and the Pareto plot of docs/tradeoff.md
# (docs/images/pareto-fit.png): per bundled prime lens, the image path's max / RMS sensor error
# over its plausible domain and its whole-system FLOPs per ray for each method, with the issue's
# measure `polyc fit LENS --degree 7 --paths image --fit-rays 20000`. One command per cell: OUT_DIR
# gets LENS--CELL.txt (stdout, the table), .log (stderr, progress) and .cmd (the command line).
#   bench/bench_fit/run_pareto.sh BUILD_DIR OUT_DIR          (e.g. build/release /tmp/pareto)
#   python3 bench/bench_fit/pareto.py OUT_DIR [docs/images/pareto-fit.png]   (table + plot)
# Cells (CELLS overrides the list and its order; cheap ones first):
#   dense7    dense minimax, degree 7 (its tay_* columns are the Taylor degree-7 cell)
#   dense5    dense minimax, degree 5
#   sparse1211, sparse600, sparse2422   --fit-flops B --fit-degree 11 (2422 only where 1211 > 4.7 um)
#   stop7     --fit-plane stop --field-map auto, dense degree 7 (the map chosen is in its .log)
#   stopsparse1211   --fit-plane stop, the map stop7 chose, --fit-flops 1211 --fit-degree 11
#   rings7    bench_fit: 3 field rings, minimax degree 7, x and y only (its FLOPs: one piece + the ring test)
# A cell whose .txt already holds a result is kept (the script resumes); LENSES, RAYS override,
# MAP sets the stop-plane sparse fits' field map (default: the one stop7 chose).
set -eu
build=${1:?usage: run_pareto.sh BUILD_DIR OUT_DIR}
out=${2:?usage: run_pareto.sh BUILD_DIR OUT_DIR}
root=$(cd "$(dirname "$0")/../.." && pwd)
polyc="$build/tools/polyc/polyc"
bench="$build/bench/bench_fit/bench_fit"
# Every bundled prime, rotationally symmetric photographic lens, the two doublets, the thick
# singlet and the four fisheyes (not: the zooms, the anamorphics, the eye, the two test systems;
# docs/fitting.md says why).
lenses=${LENSES:-"brendel-tessar double-gauss double-gauss-1930 double-gauss-angenieux wideangle wideangle-ii
  wideangle-1971 petzval petzval-kodak kreitzer-tele lensbaby edmund-nt32-921 edmund-nt49-291
  biconvex-100 fisheye fisheye-ii fisheye-iii fisheye-aspherical"}
cells=${CELLS:-"dense7 dense5 sparse1211 stop7 stopsparse1211 rings7 sparse600 sparse2422"}
rays=${RAYS:-20000}
mkdir -p "$out"

done_cell() { [ -s "$out/$1.txt" ] && grep -q '^image\|^[A-Za-z].* pw3-' "$out/$1.txt"; }
run() { # cell name, then the command
  name=$1
  shift
  if done_cell "$name"; then return 0; fi
  echo "$*" > "$out/$name.cmd"
  echo "$(date -u +%H:%M:%S) == $name" >&2
  start=$(date +%s)
  if "$@" > "$out/$name.txt" 2> "$out/$name.log"; then
    echo "   $(($(date +%s) - start)) s: $(grep -h '^image\|pw3-' "$out/$name.txt" | tail -1)" >&2
  else
    echo "   failed (see $out/$name.log)" >&2
    mv "$out/$name.txt" "$out/$name.failed"
  fi
}
fit() { # lens, then polyc fit options
  lens=$1
  shift
  "$polyc" fit "$root/lenses/$lens.lens" --paths image --fit-rays "$rays" "$@"
}
max_um() { # the max error of a cell's image line
  awk '$1 == "image" { print $3 }' "$out/$1.txt" 2> /dev/null
}
chosen_map() { # the field map --field-map auto chose in a cell
  sed -n 's/.*note: field map auto ([^)]*): \([a-z]*\) .*/\1/p' "$out/$1.log" 2> /dev/null | head -1
}

for cell in $cells; do
  for lens in $lenses; do
    c="$lens--$cell"
    case $cell in
      dense7) run "$c" fit "$lens" --degree 7 ;;
      dense5) run "$c" fit "$lens" --degree 5 ;;
      sparse600 | sparse1211) run "$c" fit "$lens" --degree 7 --fit-flops "${cell#sparse}" --fit-degree 11 ;;
      sparse2422)
        m=$(max_um "$lens--sparse1211")
        if [ -n "$m" ] && awk "BEGIN { exit !($m > 4.7) }"; then
          run "$c" fit "$lens" --degree 7 --fit-flops 2422 --fit-degree 11
        fi
        ;;
      stop7) run "$c" fit "$lens" --degree 7 --fit-plane stop --field-map auto --print-after=setup ;;
      stopsparse1211)
        map=${MAP:-$(chosen_map "$lens--stop7")}
        [ -z "$map" ] || run "$c" fit "$lens" --degree 7 --fit-plane stop --field-map "$map" --fit-flops 1211 \
          --fit-degree 11
        ;;
      rings7)
        run "$c" "$bench" --lens "$root/lenses/$lens.lens" --degrees 7 --norms minimax --pieces 3 --split field \
          --train "$rays" --test "$rays" --pool $((10 * rays)) --rounds 8 --threads 2
        ;;
      *) echo "run_pareto.sh: unknown cell '$cell'" >&2 && exit 1 ;;
    esac
  done
done
