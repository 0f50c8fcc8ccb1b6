"""Render time per sample per pixel of polyc's Mitsuba sensor against Mitsuba's perspective and
thinlens cameras on one scene (tests/python/test_mitsuba.py's, 256 x 256, `direct` integrator), in
one run, and the comparison figure (docs/images/mitsuba-compare.png): the tessar through the
polynomial sensor and through the exact inverse, a thin element through polyc and Mitsuba's thinlens.

    build/venv/bin/python bench/bench_mitsuba/bench_sensors.py [--spp 64] [--repeats 3]

Each render is done once to compile its kernels, then the cameras are timed in turn, `repeats`
rounds (the median of each).
"""

import argparse
import pathlib
import statistics
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests/python"))

import polyc  # noqa: E402
import polyc.mitsuba  # noqa: E402
import mitsuba as mi  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--size", type=int, default=256)
    ap.add_argument("--figure", default=str(ROOT / "docs/images/mitsuba-compare.png"))
    args = ap.parse_args()
    mi.set_variant("llvm_ad_rgb")
    polyc.mitsuba.register()
    import test_mitsuba as t

    tessar = t.tessar_sensor()
    cameras = {
        "perspective": {"type": "perspective", "fov": 13.7, "fov_axis": "x"},
        "thinlens": {"type": "thinlens", "fov": 13.7, "fov_axis": "x", "aperture_radius": 0.018, "focus_distance": t.FOCUS},
        "polyc tessar degree 5": tessar,
        "polyc tessar degree 7": dict(tessar, degree=7),
    }
    print(f"{args.size} x {args.size}, {args.spp} spp, llvm_ad_rgb, direct integrator; median of {args.repeats}")
    scenes = {name: t.scene(sensor, args.spp, size=args.size) for name, sensor in cameras.items()}
    for s in scenes.values():
        mi.render(s, seed=0)  # compile the kernels
    # Round robin, so that the other loads of the machine fall on every camera alike.
    runs = {name: [] for name in scenes}
    for k in range(args.repeats):
        for name, s in scenes.items():
            start = time.perf_counter()
            np.array(mi.render(s, seed=k + 1))
            runs[name].append(time.perf_counter() - start)
    times = {name: statistics.median(r) for name, r in runs.items()}
    base = times["perspective"]
    for name, sec in times.items():
        print(f"{name:24s} {1e3 * sec / args.spp:8.2f} ms per spp   {sec / base:5.2f} x perspective")

    # The figure: 96 x 96, 32 spp, the tessar (polynomial, exact) and the thin element (polyc, thinlens).
    size, spp = 96, 32
    lens = polyc.load_lens(t.THIN)
    pupil = lens.info()["entrance_pupil"]
    z = pupil["z"] / 1000
    cam = polyc.camera(polyc.load_lens(t.THIN, focus=t.FOCUS * 1000 - pupil["z"]), degree=5)
    dx = float(cam.sample(12.0, 0.0, 0.0, 0.0)["dx"][()])
    fov = float(np.degrees(2 * np.arctan(abs(dx) / np.sqrt(1 - dx * dx))))
    T = mi.ScalarTransform4f()
    to_world = T.look_at(origin=[0, 0, 0], target=[0, 0, 1], up=[0, 1, 0]) @ T.translate([0, 0, -z])
    panels = [
        t.scene(tessar, spp, size=size),
        t.scene(dict(tessar, exact=True), spp, size=size),
        t.scene({"type": "polyc", "lens": t.THIN, "focus_distance": t.FOCUS - z, "relative_illumination": False,
                 "to_world": to_world}, spp, size=size),
        t.scene({"type": "thinlens", "fov": fov, "fov_axis": "x", "aperture_radius": pupil["radius"] / 1000,
                 "focus_distance": t.FOCUS}, spp, size=size),
    ]
    images = [np.array(mi.render(s, seed=1)) for s in panels]
    gap = np.ones((size, 4, 3), dtype=images[0].dtype)
    row = np.concatenate([images[0], gap, images[1], gap, images[2], gap, images[3]], axis=1)
    mi.util.write_bitmap(args.figure, row.repeat(2, 0).repeat(2, 1))
    print("figure:", args.figure, "(tessar polynomial | tessar exact | thin element polyc | thinlens)")


if __name__ == "__main__":
    main()
