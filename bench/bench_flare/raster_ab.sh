#!/usr/bin/env bash
# Two polyflare binaries (before / after a change) on one scene, alternated in one session so that
# the load of other processes falls on both alike: per run the user + system CPU seconds of the
# whole command and the renderer's raster stage timers (CPU s of the pilot, the grids, the
# drawing, the resolve), then flarediff of the two images. docs/BENCHMARKS.md, "Rasterized ghosts".
#   bench/bench_flare/raster_ab.sh BEFORE_BIN AFTER_BIN LENS OUT_DIR REPEATS [polyflare options]
set -euo pipefail
before=$1 after=$2 lens=$3 out=$4 repeats=$5
shift 5
diff=$(dirname "$after")/flarediff
mkdir -p "$out"
for ((r = 1; r <= repeats; ++r)); do
  for tag in before after; do
    bin=$before
    [ "$tag" = after ] && bin=$after
    /usr/bin/time -f "$tag run $r: %U s user, %S s sys, %e s wall" "$bin" "$lens" --no-png --no-check \
      --out "$out/$tag.exr" "$@" 2>&1 | grep -E "paths,|raster CPU s|s user" | sed "s/^polyflare: /$tag run $r: /"
  done
done
"$diff" "$out/before.exr" "$out/after.exr" | tail -4
