"""Render a Mitsuba 3 scene through the double Gauss (lenses/double-gauss.lens) with polyc's sensor:
focused on the middle sphere at 3 m, wide open, so the spheres in front and behind blur and
the small bright spheres far behind turn into bokeh discs. Writes docs/images/mitsuba-double-gauss.png.

    build/venv/bin/python python/examples/mitsuba_double_gauss.py [--spp 256] [--out FILE.png]
"""

import argparse
import pathlib

import polyc.mitsuba  # before Dr.Jit starts: finds libLLVM 19
import mitsuba as mi

ROOT = pathlib.Path(__file__).resolve().parents[2]


def scene(sensor, spp, width=480, height=320):
    T = mi.ScalarTransform4f()
    sensor = dict(sensor)
    sensor["to_world"] = T.look_at(origin=[0, 0.15, 0], target=[0, 0.1, 1], up=[0, 1, 0])
    sensor["film"] = {"type": "hdrfilm", "width": width, "height": height, "pixel_format": "rgb"}
    sensor["sampler"] = {"type": "independent", "sample_count": spp}
    d = {
        "type": "scene",
        "integrator": {"type": "path", "max_depth": 4},
        "sensor": sensor,
        "floor": {"type": "rectangle", "to_world": T.translate([0, -0.1, 5]).rotate([1, 0, 0], -90).scale(6),
                  "bsdf": {"type": "diffuse", "reflectance": {"type": "checkerboard", "color0": 0.08, "color1": 0.6,
                                                             "to_uv": T.scale([30, 30, 1])}}},
        "key": {"type": "rectangle", "to_world": T.look_at(origin=[1.5, 3, 1.0], target=[0, 0, 3.0], up=[0, 0, 1]).scale(1.0),
                "emitter": {"type": "area", "radiance": {"type": "rgb", "value": 6.0}}},
        "sky": {"type": "constant", "radiance": {"type": "rgb", "value": [0.05, 0.06, 0.09]}},
    }
    spheres = [((0.3, 0.0, 2.0), 0.1, [0.8, 0.15, 0.1]), ((0.0, 0.0, 3.0), 0.12, [0.15, 0.6, 0.2]),
               ((-0.4, 0.0, 4.5), 0.14, [0.1, 0.25, 0.8])]
    for k, (c, r, rgb) in enumerate(spheres):
        d[f"sphere{k}"] = {"type": "sphere", "center": [c[0], c[1] + r - 0.1, c[2]], "radius": r,
                           "bsdf": {"type": "plastic", "diffuse_reflectance": {"type": "rgb", "value": rgb}}}
    # Small lights far behind the focus: the lens's bokeh (its stop, cut by its rims off axis).
    for k in range(11):
        x, y = -1.6 + 0.32 * k, 0.5 + 0.12 * (k % 3)
        d[f"bulb{k}"] = {"type": "sphere", "center": [x, y, 10.0], "radius": 0.01,
                         "emitter": {"type": "area", "radiance": {"type": "rgb", "value": [60.0, 45.0, 25.0]}}}
    return mi.load_dict(d)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spp", type=int, default=256)
    ap.add_argument("--variant", default="llvm_ad_rgb")
    ap.add_argument("--out", default=str(ROOT / "docs/images/mitsuba-double-gauss.png"))
    args = ap.parse_args()
    mi.set_variant(args.variant)
    polyc.mitsuba.register()
    s = scene({"type": "polyc", "lens": str(ROOT / "lenses/double-gauss.lens"), "degree": 5, "fit": "minimax",
               "focus_distance": 3.0, "sensor_width": 36.0}, args.spp)
    print(s.sensors()[0])
    img = mi.render(s)
    mi.util.write_bitmap(args.out, img)
    print("wrote", args.out)


if __name__ == "__main__":
    main()
