"""polyc.camera against `polyc camera` on the same IN.csv (the polynomial in float and double,
the exact inverse), the round trip through the exact tracer (polyc.trace of a camera ray lands on
its sensor point through its stop point), focus, and the errors."""

import csv
import io

import numpy as np
import pytest

import polyc
from conftest import LENSES

TESSAR = LENSES / "brendel-tessar.lens"


def samples(n=120, seed=5, width=36.0, height=24.0):
    """Uniform on the sensor x the unit aperture disk."""
    rng = np.random.default_rng(seed)
    r = np.sqrt(rng.random(n))
    phi = 2 * np.pi * rng.random(n)
    return (rng.uniform(-width / 2, width / 2, n), rng.uniform(-height / 2, height / 2, n), r * np.cos(phi),
            r * np.sin(phi))


def write_in_csv(path, xs, ys, u, v, lam=None):
    with open(path, "w") as f:
        f.write("x_sensor,y_sensor,u,v" + (",lambda_nm" if lam is not None else "") + "\n")
        for k in range(len(xs)):
            row = [xs[k], ys[k], u[k], v[k]] + ([lam[k]] if lam is not None else [])
            f.write(",".join(repr(float(a)) for a in row) + "\n")


def cli_camera(run_cli, tmp_path, columns, *args):
    write_in_csv(tmp_path / "in.csv", *columns)
    rows = list(csv.DictReader(io.StringIO(run_cli("camera", TESSAR, "--rays", tmp_path / "in.csv", *args))))
    out = {k: np.array([float(r[k]) for r in rows]) for k in ("x", "y", "dx", "dy", "weight")}
    out["status"] = [r["status"] for r in rows]
    return out


@pytest.fixture(scope="module")
def mixed_samples():
    """Uniform samples, and the edge cases: outside the aperture, the field corner at the rim."""
    xs, ys, u, v = samples()
    return (np.r_[xs, 0.0, 17.9, -17.5], np.r_[ys, 0.0, 11.9, 11.5], np.r_[u, 0.9, 0.0, -0.99],
            np.r_[v, 0.9, 0.99, -0.1])


# (precision, exact, absolute tolerance on x, y (mm) and dx, dy, weight): double to 1e-9; the
# float kernel against the CLI's double interpreter to float's rounding of a degree-5 sum.
@pytest.mark.parametrize("precision, exact, tol", [("double", False, 1e-9), ("float", False, 2e-5),
                                                   ("double", True, 1e-9)])
def test_sample_equals_polyc_camera(tessar, run_cli, tmp_path, mixed_samples, precision, exact, tol):
    cli = cli_camera(run_cli, tmp_path, mixed_samples, "--degree", 5, *(["--exact"] if exact else []))
    cam = polyc.camera(tessar, degree=5, precision=precision, exact=exact)
    rays = cam.sample(*mixed_samples)
    assert rays["x"].dtype == np.dtype(cam.dtype)
    assert list(cam.status_text(rays)) == cli["status"]
    statuses = set(cli["status"])
    assert "ok" in statuses and "outside-aperture" in statuses and any(s.startswith("vignetted:") for s in statuses)
    for k in ("x", "y", "dx", "dy", "weight"):
        scale = 1.0 if k in ("x", "y") else 1e-2  # directions and weights are ~100x smaller than mm
        np.testing.assert_allclose(rays[k], cli[k], rtol=0, atol=tol * scale if precision == "float" else tol,
                                   equal_nan=True, err_msg=k)


def test_band_equals_polyc_camera(tessar, run_cli, tmp_path):
    xs, ys, u, v = samples(40, seed=8)
    lam = np.linspace(450.0, 650.0, len(xs))  # the CLI makes lambda an input over the column's range
    cli = cli_camera(run_cli, tmp_path, (xs, ys, u, v, lam), "--degree", 5)
    cam = polyc.camera(tessar, degree=5, precision="double", band=(450.0, 650.0))
    assert cam.inputs == ["x_sensor", "y_sensor", "u", "v", "lambda"] and cam.band == (450.0, 650.0)
    rays = cam.sample(xs, ys, u, v, lambda_nm=lam)
    assert list(cam.status_text(rays)) == cli["status"]
    for k in ("x", "y", "dx", "dy", "weight"):
        np.testing.assert_allclose(rays[k], cli[k], rtol=0, atol=1e-9, err_msg=k)


def test_exact_inverse_round_trip(tessar):
    xs, ys, u, v = samples(200, seed=11)
    cam = polyc.camera(tessar, exact=True)
    rays = cam.sample(xs, ys, u, v)
    ok = rays["status"] == 0
    assert ok.sum() > 100
    t = polyc.trace(tessar, rays["x"][ok], rays["y"][ok], rays["dx"][ok], rays["dy"][ok], lambda_nm=cam.lambda_nm)
    assert np.all(t["status"] == 0)
    assert np.abs(np.hypot(t["x"] - xs[ok], t["y"] - ys[ok])).max() < 1e-6
    r = cam.stop_radius
    assert np.abs(np.hypot(t["stop1_x"] - u[ok] * r, t["stop1_y"] - v[ok] * r)).max() < 1e-6
    assert np.all(rays["weight"][ok] > 0) and np.all(rays["weight"][~ok] == 0)
    assert cam.accuracy()["method"] == "exact"


@pytest.mark.parametrize("fit", [None, "minimax"])
def test_polynomial_round_trip_within_its_accuracy(tessar, fit):
    cam = polyc.camera(tessar, degree=5, fit=fit, precision="double")
    acc = cam.accuracy(rays=1000)
    assert acc["measured"] and acc["method"] == (fit or "taylor") and acc["rays"] > 500
    xs, ys, u, v = samples(300, seed=12)
    exact = polyc.camera(tessar, exact=True).sample(xs, ys, u, v)
    rays = cam.sample(xs, ys, u, v)
    ok = exact["status"] == 0  # the domain the accuracy is measured over
    t = polyc.trace(tessar, rays["x"][ok], rays["y"][ok], rays["dx"][ok], rays["dy"][ok], lambda_nm=cam.lambda_nm)
    err = np.hypot(t["x"] - xs[ok], t["y"] - ys[ok])
    # Other samples than the measured ones: the worst may exceed the measured worst a little.
    assert np.nanmax(err) <= 1.5 * acc["max_error"]
    assert np.sqrt(np.mean(err ** 2)) <= 1.5 * acc["rms_error"]
    if fit:  # the refit spreads the error: degree 5 minimax within 10 um on the tessar (docs/camera.md)
        assert acc["max_error"] < 0.01


def test_lens_focused_by_load_moves_the_camera_sensor(run_cli, tmp_path):
    near = polyc.load_lens(TESSAR, focus="2 m")
    far = polyc.load_lens(TESSAR)
    xs, ys, u, v = samples(60, seed=13)
    rays = polyc.camera(near, exact=True).sample(xs, ys, u, v)
    cli = cli_camera(run_cli, tmp_path, (xs, ys, u, v), "--exact", "--degree", 5, "--focus", "2m")  # the same sensor
    assert list(polyc.camera(near, exact=True).status_text(rays)) == cli["status"]
    for k in ("x", "y", "dx", "dy", "weight"):
        np.testing.assert_allclose(rays[k], cli[k], rtol=0, atol=1e-9, equal_nan=True, err_msg=k)
    ok = rays["status"] == 0
    on_near = polyc.trace(near, rays["x"][ok], rays["y"][ok], rays["dx"][ok], rays["dy"][ok])
    on_far = polyc.trace(far, rays["x"][ok], rays["y"][ok], rays["dx"][ok], rays["dy"][ok])
    assert np.hypot(on_near["x"] - xs[ok], on_near["y"] - ys[ok]).max() < 1e-6
    # The focused sensor is ~5 mm further back: the same rays miss the infinity sensor's points.
    assert np.hypot(on_far["x"] - xs[ok], on_far["y"] - ys[ok]).max() > 0.1


def test_focus_as_an_input_equals_a_fixed_shift(tessar):
    xs, ys, u, v = samples(40, seed=14, width=18, height=12)
    varying = polyc.camera(tessar, exact=True, focus_shift=1.0, focus_range=1.0)
    fixed = polyc.camera(tessar, exact=True, focus_shift=1.5)
    a = varying.sample(xs, ys, u, v, focus_shift=1.5)
    b = fixed.sample(xs, ys, u, v)
    assert np.array_equal(a["status"], b["status"]) and (a["status"] == 0).sum() > 20
    for k in ("x", "y", "dx", "dy", "weight"):
        np.testing.assert_allclose(a[k], b[k], rtol=0, atol=1e-9, equal_nan=True, err_msg=k)
    poly = polyc.camera(tessar, degree=5, focus_shift=1.0, focus_range=1.0, precision="double")
    assert poly.inputs == ["x_sensor", "y_sensor", "u", "v", "focus"]
    p = poly.sample(xs, ys, u, v, focus_shift=np.full(len(xs), 1.5))
    ok = b["status"] == 0
    assert np.abs(p["x"][ok] - b["x"][ok]).max() < 0.05  # the polynomial near the exact one (mm at the front)


def test_sample_broadcasts_and_keeps_the_shape(tessar):
    cam = polyc.camera(tessar, degree=3)
    xs = np.linspace(-10, 10, 12, dtype=np.float32).reshape(3, 4)
    rays = cam.sample(xs, 2.0, 0.3, -0.2)
    assert all(rays[k].shape == (3, 4) for k in ("x", "y", "dx", "dy", "weight", "T", "status"))
    assert rays["x"].dtype == np.float32 and rays["status"].dtype == np.int32
    one = cam.sample(float(xs[1, 2]), 2.0, 0.3, -0.2)
    assert one["x"].shape == () and one["x"] == rays["x"][1, 2]
    assert cam.status_text(rays).shape == (3, 4)


def test_camera_errors_are_clear(tessar):
    cam = polyc.camera(tessar, degree=3, precision="double")
    rays = cam.sample([0.0, 0.0, np.nan], [0.0, 0.0, 0.0], [0.8, 0.8, 0.0], [0.6, 0.61, 0.0])
    assert list(cam.status_text(rays)) == ["ok", "outside-aperture", "bad-input"]
    assert list(rays["weight"][1:]) == [0.0, 0.0]
    with pytest.raises(ValueError, match=r"input shapes do not match: x_sensor \(4,\), y_sensor \(5,\)"):
        cam.sample(np.zeros(4), np.zeros(5), 0.0, 0.0)
    with pytest.raises(TypeError, match="u: expected real numbers.*<U"):
        cam.sample(0.0, 0.0, "a", 0.0)
    with pytest.raises(ValueError, match="built for 587.56 nm; build it with band"):
        cam.sample(0.0, 0.0, 0.0, 0.0, lambda_nm=450.0)
    with pytest.raises(ValueError, match="focus_range"):
        cam.sample(0.0, 0.0, 0.0, 0.0, focus_shift=1.0)
    with pytest.raises(ValueError, match="pass lambda_nm"):
        polyc.camera(tessar, degree=2, band=(450, 650)).sample(0.0, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="precision 'half'"):
        polyc.camera(tessar, precision="half")
    with pytest.raises(ValueError, match="exact inverse computes in double"):
        polyc.camera(tessar, exact=True, precision="float")
    with pytest.raises(ValueError, match="fit 'spline'"):
        polyc.camera(tessar, fit="spline")
    with pytest.raises(ValueError, match="exact=True"):
        polyc.camera(tessar, fit="lsq", exact=True)
    with pytest.raises(ValueError, match="degree 40 is out of range"):
        polyc.camera(tessar, degree=40)
    with pytest.raises(ValueError, match="zoom"):
        polyc.camera(tessar, zoom="tele")
    with pytest.raises(ValueError, match="puts the sensor in front of the last surface"):
        polyc.camera(tessar, focus_shift=-1000.0)


@pytest.mark.parametrize("precision, tol", [("double", 1e-10), ("float", 2e-5)])
def test_system_in_numpy_reproduces_sample(tessar, mixed_samples, precision, tol):
    # Camera.system() evaluated in NumPy (docs/python.md's formula) gives sample()'s rays: to float64
    # rounding against the double kernel, to float32's against the float one (x, y in mm; the
    # directions and weights ~100x smaller, so 1e-2 x tol there).
    cam = polyc.camera(tessar, degree=5, fit="minimax", precision=precision)
    s = cam.system()
    assert s["inputs"] == ["x_sensor", "y_sensor", "u", "v"] and s["direction"] == "towards the scene"
    assert s["stop_radius"] == cam.stop_radius and s["sensor"] == cam.sensor and s["method"] == "minimax"
    assert s["aperture_outputs"] == [f"aperture{k}" for k in cam.aperture_surfaces]
    xs, ys, u, v = mixed_samples
    p = (np.stack([xs, ys, u, v]) - s["offset"][:, None]) / s["scale"][:, None]
    terms = s["coefficients"][:, None] * np.prod(p[None] ** s["exponents"][:, :, None], axis=1)
    values = np.zeros((len(s["outputs"]), len(xs)))
    np.add.at(values, s["output"], terms)
    out = dict(zip(s["outputs"], values))
    rays = cam.sample(xs, ys, u, v)
    vignetted = np.max([out[k] for k in s["aperture_outputs"]], axis=0) > 1
    outside = u * u + v * v > 1
    np.testing.assert_array_equal(rays["status"] == 1, vignetted & ~outside)
    np.testing.assert_array_equal(rays["status"] == 2, outside)
    ok = rays["status"] == 0
    assert ok.sum() > 100
    for k, sign, scale in (("x", 1, 1.0), ("y", 1, 1.0), ("dx", -1, 1e-2), ("dy", -1, 1e-2), ("weight", 1, 1e-2)):
        np.testing.assert_allclose(rays[k][ok], sign * out[k][ok], rtol=0, atol=tol * scale, err_msg=k)
    # The evaluator polyc.mitsuba compiles from the same arrays, on NumPy arrays.
    from polyc.mitsuba import PolynomialEvaluator

    evaluator = PolynomialEvaluator(s)
    again = evaluator(xs, ys, u, v)
    for k in s["outputs"]:
        np.testing.assert_allclose(again[k], out[k], rtol=1e-12, atol=1e-12, err_msg=k)


def test_fisheye_camera_surface_front_and_image_circle():
    # front="auto" takes the surface front and the image circle for the fisheye (docs/camera.md):
    # sample() still returns the vertex-plane ray into the lens, which polyc.trace lands on its
    # sensor point; the frame's corner has no ray.
    lens = polyc.load_lens(str(LENSES / "fisheye-ii.lens"))
    cam = polyc.camera(lens, degree=7, fit="lsq", precision="double")
    s = cam.system()
    assert s["front"] == "surface" and s["image_circle_radius"] > 10
    assert "sx" in s["outputs"] and "z" in s["outputs"] and "circle" in s["outputs"]
    xs, ys, u, v = samples(300, seed=13, width=2 * 13.0, height=2 * 12.0)
    exact = polyc.camera(lens, exact=True, front="surface", domain="circle").sample(xs, ys, u, v)
    rays = cam.sample(xs, ys, u, v)
    ok = (exact["status"] == 0) & (rays["status"] == 0)
    assert ok.sum() > 80
    t = polyc.trace(lens, rays["x"][ok], rays["y"][ok], rays["dx"][ok], rays["dy"][ok], lambda_nm=cam.lambda_nm)
    hit = t["status"] == 0
    assert hit.mean() > 0.97  # the rest cross the edge of a thin element (docs/camera.md)
    err = np.hypot(t["x"][hit] - xs[ok][hit], t["y"][hit] - ys[ok][hit])
    assert err.max() < 0.09 and np.sqrt(np.mean(err ** 2)) < 0.02
    corner = cam.sample(17.0, 11.0, 0.0, 0.0)
    assert str(cam.status_text(corner)[()]) == "outside-image-circle"


def test_camera_aperture_degree_and_refit(tessar):
    # Aperture outputs at degree 3, refitted: fewer terms than the ray's, a camera that still
    # answers vignetting (docs/camera.md, "The FLOPs are the aperture outputs'").
    cam = polyc.camera(tessar, degree=5, fit="lsq", aperture_degree=3, fit_apertures=True, precision="double")
    s = cam.system()
    counts = np.bincount(s["output"], minlength=len(s["outputs"]))
    first = s["outputs"].index(s["aperture_outputs"][0])
    assert counts[first] < counts[s["outputs"].index("x")]
    xs, ys, u, v = samples(400, seed=14)
    exact = polyc.camera(tessar, exact=True).sample(xs, ys, u, v)
    rays = cam.sample(xs, ys, u, v)
    assert np.mean((rays["status"] == 0) != (exact["status"] == 0)) < 0.03
    with pytest.raises(ValueError, match="fit_apertures"):
        polyc.camera(tessar, fit_apertures=True)


def test_sparse_camera_equals_polyc_camera(tessar, run_cli, tmp_path):
    # fit_flops: the sparse fit under a FLOP budget (docs/camera.md, "Sparse cameras"), the same
    # camera as `polyc camera --fit-flops` (deterministic for the default seed); within its budget
    # and a few um of the exact inverse's sensor point on the tessar.
    args = dict(degree=5, fit="lsq", aperture_degree=3, fit_flops=613, fit_degree=7, precision="double")
    cam = polyc.camera(tessar, **args)
    s = cam.system()
    assert int(np.asarray(s["exponents"]).sum(axis=1).max()) > 5  # terms beyond the Taylor camera's degree
    xs, ys, u, v = samples(60, seed=21)
    ours = cam.sample(xs, ys, u, v)
    theirs = cli_camera(run_cli, tmp_path, (xs, ys, u, v), "--degree", "5", "--fit", "lsq", "--aperture-degree", "3",
                        "--fit-flops", "613", "--fit-degree", "7")
    for k in ("x", "y", "dx", "dy", "weight"):
        np.testing.assert_allclose(ours[k], theirs[k], rtol=0, atol=1e-9, equal_nan=True)
    acc = cam.accuracy(rays=300)
    assert acc["max_error"] < 0.004  # measured 0.96 um (the C++ test's case)
    with pytest.raises(ValueError, match="fit_flops"):
        polyc.camera(tessar, fit_flops=613)
    with pytest.raises(RuntimeError, match="budget of 10 FLOPs"):
        polyc.camera(tessar, degree=5, fit="lsq", fit_flops=10)
