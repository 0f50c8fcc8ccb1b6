#!/bin/sh
# Runs every fuzzer (lens formats, glass catalogs, polynomial CSV) for a bounded time: tests/fuzz/run.sh SECONDS [BUILD_DIR]
# Builds nothing: configure and build the `fuzz` preset first
#   cmake --preset fuzz && cmake --build --preset fuzz --target fuzz_dsl fuzz_fx fuzz_dat fuzz_zmx fuzz_glass fuzz_poly_csv
# Each fuzzer starts from its seed corpus (tests/fuzz/corpus/FORMAT, never modified: new
# inputs go to a scratch folder). Exits non-zero if any fuzzer finds a crash, leak or hang.
set -eu
seconds=${1:?usage: run.sh SECONDS [BUILD_DIR]}
here=$(cd "$(dirname "$0")" && pwd)
build=${2:-$here/../../build/fuzz}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
for format in dsl fx dat zmx glass poly_csv; do
  exe=$build/tests/fuzz/fuzz_$format
  if [ ! -x "$exe" ]; then echo "run.sh: $exe is not built" >&2; exit 2; fi
  mkdir -p "$work/$format"
  echo "== fuzz_$format for ${seconds}s"
  # -max_len bounds inputs, -timeout catches hangs, -rss_limit_mb catches memory blow-ups.
  if ! "$exe" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
       -artifact_prefix="$work/$format/" -print_final_stats=1 "$work/$format" "$here/corpus/$format"; then
    echo "run.sh: fuzz_$format failed; reproducer:" >&2
    ls "$work/$format"/crash-* "$work/$format"/leak-* "$work/$format"/timeout-* "$work/$format"/oom-* 2>/dev/null >&2 || true
    mkdir -p "$here/../../out/fuzz-artifacts"
    cp "$work/$format"/crash-* "$work/$format"/leak-* "$work/$format"/timeout-* "$work/$format"/oom-* \
       "$here/../../out/fuzz-artifacts/" 2>/dev/null || true
    status=1
  fi
done
exit $status
