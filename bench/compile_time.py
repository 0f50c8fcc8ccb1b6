#!/usr/bin/env python3
"""Compile time of the anamorphic lens, two polyc builds side by side (alternating runs).

    python3 bench/compile_time.py OLD_POLYC NEW_POLYC [LENS] [RUNS]

Prints the median and minimum wall time of `polyc compile LENS --degree D -q` for D = 3 and 5
(docs/BENCHMARKS.md, paths section). Run it from the repository root on an idle machine.
"""
import statistics
import subprocess
import sys
import tempfile
import time


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    builds = {"old": sys.argv[1], "new": sys.argv[2]}
    lens = sys.argv[3] if len(sys.argv) > 3 else "lenses/canon-anamorphic-42.lens"
    runs = int(sys.argv[4]) if len(sys.argv) > 4 else 7
    with tempfile.TemporaryDirectory() as out:
        for degree in ("3", "5"):
            times = {name: [] for name in builds}
            for _ in range(runs):
                for name, polyc in builds.items():
                    t0 = time.perf_counter()
                    subprocess.run([polyc, "compile", lens, "--degree", degree, "-o", f"{out}/{name}.so", "-q"],
                                   check=True, capture_output=True)
                    times[name].append(time.perf_counter() - t0)
            line = ", ".join(f"{n} median {statistics.median(t):.3f} s (min {min(t):.3f})" for n, t in times.items())
            print(f"degree {degree}: {line}")


if __name__ == "__main__":
    main()
