#!/usr/bin/env bash
# Runs every fuzzer (lens formats, glass catalogs, polynomial CSV) for a bounded time: tests/fuzz/run.sh SECONDS [BUILD_DIR]
# Builds nothing: configure and build the `fuzz` preset first
#   cmake --preset fuzz && cmake --build --preset fuzz --target fuzz_dsl fuzz_fx fuzz_dat fuzz_zmx fuzz_glass fuzz_poly_csv
# Each fuzzer starts from its seed corpus (tests/fuzz/corpus/FORMAT, never modified: new
# inputs go to a scratch folder). FUZZ_JOBS fuzzers run at once (default: the core count), each
# single-threaded, so the wall time is SECONDS × 6 / FUZZ_JOBS. Exits non-zero if any fuzzer
# finds a crash, leak or hang.
set -euo pipefail
seconds=${1:?usage: run.sh SECONDS [BUILD_DIR]}
here=$(cd "$(dirname "$0")" && pwd)
build=${2:-$here/../../build/fuzz}
jobs=${FUZZ_JOBS:-$(nproc)}
formats=(dsl fx dat zmx glass poly_csv)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for format in "${formats[@]}"; do
  if [ ! -x "$build/tests/fuzz/fuzz_$format" ]; then
    echo "run.sh: $build/tests/fuzz/fuzz_$format is not built" >&2
    exit 2
  fi
done

fuzz() { # FORMAT: runs one fuzzer, its log in $work/FORMAT.log, its artifacts in $work/FORMAT/
  local format=$1
  mkdir -p "$work/$format"
  # -max_len bounds inputs, -timeout catches hangs, -rss_limit_mb catches memory blow-ups.
  if "$build/tests/fuzz/fuzz_$format" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$work/$format/" -print_final_stats=1 "$work/$format" "$here/corpus/$format" \
    >"$work/$format.log" 2>&1; then
    echo ok >"$work/$format.status"
  else
    echo failed >"$work/$format.status"
  fi
}

running=0
for format in "${formats[@]}"; do
  echo "== fuzz_$format for ${seconds}s"
  fuzz "$format" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n
    running=$((running - 1))
  fi
done
wait

status=0
for format in "${formats[@]}"; do
  echo "== fuzz_$format: $(cat "$work/$format.status")"
  grep -E '^(stat::|Done|INFO: Running)' "$work/$format.log" || true
  if [ "$(cat "$work/$format.status")" != ok ]; then
    tail -n 40 "$work/$format.log" >&2
    echo "run.sh: fuzz_$format failed; reproducer:" >&2
    mkdir -p "$here/../../out/fuzz-artifacts"
    for kind in crash leak timeout oom; do
      for f in "$work/$format/$kind"-*; do
        [ -e "$f" ] && ls "$f" >&2 && cp "$f" "$here/../../out/fuzz-artifacts/"
      done
    done
    status=1
  fi
done
exit $status
