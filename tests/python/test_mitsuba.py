"""polyc.mitsuba: the sensor "polyc" in Mitsuba 3 on a small scene (a checkerboard plane, two
spheres, an area light; 64 x 64): the polynomial sensor against the same sensor with the exact
inverse, a thin element against Mitsuba's own thin-lens camera, llvm_ad_rgb against scalar_rgb.
Images are compared with the noise floor: the RMS difference of two renders with other seeds."""

import numpy as np
import pytest

import polyc
from conftest import LENSES, ROOT

import polyc.mitsuba as mitsuba_plugin  # mitsuba (and OpenEXR) come from scripts/test-python.sh's venv
import drjit as dr
import mitsuba as mi

TESSAR = str(LENSES / "brendel-tessar.lens")
THIN = str(ROOT / "tests/python/data/thin-element.lens")
FOCUS = 1.5  # m: the blue sphere's distance


def scene(sensor, spp, size=64):
    """The test scene in metres, the camera at the origin looking along +z."""
    T = mi.ScalarTransform4f()
    sensor = dict(sensor)
    sensor.setdefault("to_world", T.look_at(origin=[0, 0, 0], target=[0, 0, 1], up=[0, 1, 0]))
    sensor["film"] = {"type": "hdrfilm", "width": size, "height": size, "rfilter": {"type": "box"}, "pixel_format": "rgb"}
    sensor["sampler"] = {"type": "independent", "sample_count": spp}
    checker = {"type": "checkerboard", "color0": 0.1, "color1": 0.8, "to_uv": T.scale([6, 6, 1])}
    return mi.load_dict({
        "type": "scene",
        "integrator": {"type": "direct"},
        "sensor": sensor,
        "board": {"type": "rectangle", "to_world": T.translate([0, 0, 3.0]).rotate([0, 1, 0], 180).scale(0.8),
                  "bsdf": {"type": "diffuse", "reflectance": checker}},
        "near": {"type": "sphere", "center": [0.05, 0.04, 1.0], "radius": 0.035,
                 "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.8, 0.2, 0.1]}}},
        "focused": {"type": "sphere", "center": [-0.07, -0.05, FOCUS], "radius": 0.06,
                    "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.1, 0.3, 0.8]}}},
        "light": {"type": "rectangle",
                  "to_world": T.look_at(origin=[0.5, 1.5, 0.5], target=[0, 0, 1.8], up=[0, 0, 1]).scale(0.4),
                  "emitter": {"type": "area", "radiance": {"type": "rgb", "value": 8.0}}},
        "ambient": {"type": "constant", "radiance": {"type": "rgb", "value": 0.05}},
    })


def render(s, seed):
    return np.array(mi.render(s, seed=seed), dtype=np.float64)


def rms(a):
    return float(np.sqrt(np.mean(np.square(a))))


@pytest.fixture
def llvm():
    mi.set_variant("llvm_ad_rgb")
    mitsuba_plugin.register()


def tessar_sensor(**extra):
    return {"type": "polyc", "lens": TESSAR, "focus_distance": FOCUS, "sensor_width": 24.0, **extra}


def test_polynomial_sensor_equals_the_exact_camera(llvm):
    spp = 8
    poly = scene(tessar_sensor(), spp)
    exact = scene(tessar_sensor(exact=True), spp)
    p1, p2, e1 = render(poly, 1), render(poly, 2), render(exact, 1)
    floor = rms(p1 - p2)  # measured 0.047 (mean pixel 0.085)
    assert 0.02 < floor < 0.1 and 0.05 < p1.mean() < 0.15
    # Other seeds: the difference is the noise floor (measured 1.0004 x it), no bias beyond 10 % of it.
    assert rms(p2 - e1) <= 1.1 * floor
    # The same seed draws the same samples: only the rays' differences (degree-5 minimax camera,
    # micrometres on the sensor) remain, measured 5.7 % of the noise floor.
    assert rms(p1 - e1) <= 0.15 * floor
    assert abs(p1.mean() - e1.mean()) <= 0.01 * e1.mean()


def test_thin_element_equals_mitsuba_thinlens(llvm):
    # f = 200 mm, f/8, focused at 1.5 m; thinlens with the same pupil (radius and place), focus and
    # field of view (the chief ray at the sensor's edge). polyc's sensor without the relative
    # illumination (weight 1, as thinlens), its first vertex the pupil's distance behind the origin.
    lens = polyc.load_lens(THIN)
    pupil = lens.info()["entrance_pupil"]
    z = pupil["z"] / 1000
    cam = polyc.camera(polyc.load_lens(THIN, focus=FOCUS * 1000 - pupil["z"]), degree=5)
    dx = float(cam.sample(12.0, 0.0, 0.0, 0.0)["dx"][()])
    fov = float(np.degrees(2 * np.arctan(abs(dx) / np.sqrt(1 - dx * dx))))
    T = mi.ScalarTransform4f()
    to_world = T.look_at(origin=[0, 0, 0], target=[0, 0, 1], up=[0, 1, 0]) @ T.translate([0, 0, -z])
    spp = 32
    ours = scene({"type": "polyc", "lens": THIN, "focus_distance": FOCUS - z, "relative_illumination": False,
                  "to_world": to_world}, spp)
    theirs = scene({"type": "thinlens", "fov": fov, "fov_axis": "x", "aperture_radius": pupil["radius"] / 1000,
                    "focus_distance": FOCUS}, spp)
    a1, b1, b2 = render(ours, 1), render(theirs, 1), render(theirs, 2)
    floor = rms(b1 - b2)  # measured 0.0244
    assert 0.01 < floor < 0.05
    assert rms(a1 - b2) <= 1.05 * floor  # measured 0.9998 x
    # The comparison can tell: the same image mirrored is 5 noise floors away.
    assert rms(a1[:, ::-1] - b2) > 2 * floor
    assert abs(a1.mean() - b1.mean()) <= 0.01 * b1.mean()


SAMPLES = [((0.5, 0.5), (0.5, 0.5)), ((0.1, 0.2), (0.9, 0.3)), ((0.85, 0.6), (0.2, 0.75)), ((0.02, 0.97), (0.5, 0.1)),
           ((0.99, 0.01), (0.95, 0.95))]


def rays_of(sensor):
    """sample_ray of SAMPLES in the current variant: origins, directions, weights (NumPy)."""
    out = []
    if mi.variant().startswith("scalar"):
        for pos, ap in SAMPLES:
            ray, w = sensor.sample_ray(0.0, 0.5, mi.Point2f(pos), mi.Point2f(ap))
            out.append(np.r_[np.array(ray.o), np.array(ray.d), np.array(w)[0]])
        return np.array(out)
    pos = mi.Point2f([p[0] for p, _ in SAMPLES], [p[1] for p, _ in SAMPLES])
    ap = mi.Point2f([a[0] for _, a in SAMPLES], [a[1] for _, a in SAMPLES])
    ray, w = sensor.sample_ray(0.0, 0.5, pos, ap)
    return np.c_[np.array(ray.o).T, np.array(ray.d).T, np.array(w)[0]]


def test_scalar_and_llvm_agree():
    images, rays = {}, {}
    for variant in ("llvm_ad_rgb", "scalar_rgb"):
        mi.set_variant(variant)
        mitsuba_plugin.register()
        s = scene(tessar_sensor(), 4)
        rays[variant] = rays_of(s.sensors()[0])
        images[variant] = render(s, 1)
        if variant == "llvm_ad_rgb":
            images["llvm seed 2"] = render(s, 2)
    mi.set_variant("llvm_ad_rgb")
    # The same samples give the same rays (Dr.Jit's float32 kernel vs Python's float64): 1e-6 m, 1e-5.
    llvm_rays, scalar_rays = rays["llvm_ad_rgb"], rays["scalar_rgb"]
    assert (llvm_rays[:, 6] > 0).all()
    np.testing.assert_allclose(llvm_rays[:, :3], scalar_rays[:, :3], rtol=0, atol=1e-6)
    np.testing.assert_allclose(llvm_rays[:, 3:], scalar_rays[:, 3:], rtol=1e-5, atol=1e-6)
    # The images: scalar and llvm draw other random numbers, so they differ by the noise floor.
    floor = rms(images["llvm_ad_rgb"] - images["llvm seed 2"])
    assert rms(images["scalar_rgb"] - images["llvm seed 2"]) <= 1.1 * floor
    assert abs(images["scalar_rgb"].mean() - images["llvm_ad_rgb"].mean()) <= 0.02 * images["llvm_ad_rgb"].mean()


def test_spectral_variant_passes_the_wavelength():
    mi.set_variant("llvm_ad_spectral")
    try:
        mitsuba_plugin.register()
        s = scene(tessar_sensor(), 16)
        sensor = s.sensors()[0]
        assert sensor.camera.inputs == ["x_sensor", "y_sensor", "u", "v", "lambda"]
        # One sensor point, the aperture's rim, three wavelength samples: the hero wavelength
        # bends the ray (the tessar's residual chromatic aberration), the others get no weight.
        ray, w = sensor.sample_ray(0.0, mi.Float([0.1, 0.5, 0.9]), mi.Point2f([0.5] * 3, [0.5] * 3),
                                   mi.Point2f([0.95] * 3, [0.5] * 3))
        lam = np.array(ray.wavelengths)[0]
        d = np.array(ray.d)
        assert len(set(np.round(lam, 3))) == 3 and len(set(np.round(d[0], 9))) == 3
        w = np.array(w)
        assert (w[0] > 0).all() and (w[1:] == 0).all()
        spectral = render(s, 1).mean(axis=(0, 1))
    finally:
        mi.set_variant("llvm_ad_rgb")
    mitsuba_plugin.register()
    rgb = render(scene(tessar_sensor(), 16), 1).mean(axis=(0, 1))
    # The RGB scene upsampled to spectra gives the same image on average: measured within 1.5 %.
    np.testing.assert_allclose(spectral, rgb, rtol=0.04)


def test_vignetted_samples_have_zero_weight(llvm):
    # The film's top-left corner on a 36 x 36 mm sensor, a grid of aperture samples: the tessar's
    # front and back elements cut part of the stop disk there.
    s = scene(tessar_sensor(sensor_width=36.0), 4).sensors()[0]
    n = 24
    a = (np.arange(n * n) % n + 0.5) / n
    b = (np.arange(n * n) // n + 0.5) / n
    ap = mi.Point2f(a, b)
    _, w = s.sample_ray(0.0, 0.5, mi.Point2f(np.zeros(n * n), np.zeros(n * n)), ap)
    w = np.array(w)[0]
    disk = mi.warp.square_to_uniform_disk_concentric(ap)
    system = s.camera.system()
    out = mitsuba_plugin.PolynomialEvaluator(system)(18.0, -18.0, np.array(disk.x, np.float64),
                                                     np.array(disk.y, np.float64))
    vignetted = np.max([out[k] for k in system["aperture_outputs"]], axis=0) > 1
    assert 0.1 < vignetted.mean() < 0.9  # both kinds of sample are there
    assert (w[vignetted] == 0).all() and (w[~vignetted] > 0).all()


def test_relative_illumination_and_f_number(llvm):
    s = scene(tessar_sensor(), 4).sensors()[0]
    pos = mi.Point2f([0.5, 0.5], [0.5, 0.5])
    ap = mi.Point2f([0.5, 0.5], [0.5, 0.5])
    _, w = s.sample_ray(0.0, 0.5, pos, ap)
    # Normalized by the mean weight at the sensor's centre: the chief ray's weight over the mean.
    cam = s.camera
    np.testing.assert_allclose(np.array(w)[0], cam.sample(0.0, 0.0, 0.0, 0.0)["weight"][()] / s.axis_weight,
                               rtol=1e-5)
    stopped = scene(tessar_sensor(f_number=8.0), 4).sensors()[0]
    assert stopped.aperture_scale == pytest.approx(polyc.load_lens(TESSAR).info()["f_number"] / 8.0)


def test_rays_differentiate_through_the_polynomial(llvm):
    # Dr.Jit's AD through sample_ray: d(direction)/d(film x) by reverse mode against a central
    # difference of the same kernel in float64 NumPy (the exported polynomial).
    sensor = scene(tessar_sensor(), 1).sensors()[0]
    px = mi.Float([0.3, 0.6, 0.8])
    dr.enable_grad(px)
    ray, _ = sensor.sample_ray(0.0, 0.5, mi.Point2f(px, mi.Float([0.4, 0.5, 0.7])), mi.Point2f(0.3, 0.6))
    dr.backward(dr.sum(ray.d.x))
    grad = np.array(dr.grad(px))
    system = sensor.camera.system()
    evaluate = mitsuba_plugin.PolynomialEvaluator(system, ["dx", "dy"])
    disk = mi.warp.square_to_uniform_disk_concentric(mi.Point2f(0.3, 0.6))
    u, v = float(disk.x[0]), float(disk.y[0])
    ys = (np.array([0.4, 0.5, 0.7]) - 0.5) * 24.0

    def direction_x(p):
        out = evaluate((0.5 - p) * 24.0, ys, u, v)
        dz = np.sqrt(1 - out["dx"] ** 2 - out["dy"] ** 2)
        return -out["dx"] / np.sqrt(out["dx"] ** 2 + out["dy"] ** 2 + dz ** 2)

    p, h = np.array([0.3, 0.6, 0.8]), 1e-6
    numeric = (direction_x(p + h) - direction_x(p - h)) / (2 * h)
    assert np.abs(numeric).min() > 0.1  # the field angle moves with the film position
    np.testing.assert_allclose(grad, numeric, rtol=1e-3)


def test_errors(llvm):
    # Mitsuba wraps a plugin's exception in a RuntimeError that carries its message.
    with pytest.raises((ValueError, RuntimeError), match="'lens'"):
        mi.load_dict({"type": "polyc"})
    with pytest.raises((ValueError, RuntimeError), match="f_number 1 is wider"):
        scene(tessar_sensor(f_number=1.0), 1)
    with pytest.raises((ValueError, RuntimeError), match="fit 'cubic'"):
        scene(tessar_sensor(fit="cubic"), 1)
    with pytest.raises((ValueError, RuntimeError), match="missing.lens"):
        scene({"type": "polyc", "lens": str(LENSES / "missing.lens")}, 1)


def test_libllvm_is_found(llvm, monkeypatch):
    path = mitsuba_plugin.find_libllvm()
    assert path is not None and "LLVM" in path
    # Without one, a sensor in an llvm variant says what to install instead of Dr.Jit aborting.
    monkeypatch.setattr(mitsuba_plugin, "_LIBLLVM", None)
    with pytest.raises((RuntimeError, ValueError), match="apt-get install libllvm19"):
        scene(tessar_sensor(), 1)
