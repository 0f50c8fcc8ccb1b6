"""The Python module against the command line on the same inputs (polyc trace, polyc eval,
polyc info), its own consistency (system() evaluated in NumPy equals eval()), and its errors."""

import csv
import io

import numpy as np
import pytest

import polyc
from conftest import LENSES, ROOT


def rays(n=64, seed=3, radius=9.0, field=0.08):
    """Rays at the first vertex plane: positions inside `radius` mm, directions within `field`."""
    rng = np.random.default_rng(seed)
    r = radius * np.sqrt(rng.random(n))
    phi = 2 * np.pi * rng.random(n)
    return r * np.cos(phi), r * np.sin(phi), rng.uniform(-field, field, n), rng.uniform(-field, field, n)


def write_csv(path, x, y, dx, dy):
    with open(path, "w") as f:
        f.write("x,y,dx,dy\n")
        for row in zip(x, y, dx, dy):
            f.write(",".join(repr(float(v)) for v in row) + "\n")


def read_csv(text):
    rows = list(csv.DictReader(io.StringIO(text)))
    return {k: [r[k] for r in rows] for k in rows[0]}


def numbers(column):
    return np.array([float(v) for v in column])


def test_info_matches_polyc_info(tessar, run_cli):
    info = tessar.info()
    text = run_cli("info", LENSES / "brendel-tessar.lens")
    assert info["surfaces"] and len(info["surfaces"]) == 8 and info["stop"] == 4
    # `polyc info` prints the same first-order data; its focal length line carries efl.
    line = next(l for l in text.splitlines() if "focal length" in l)
    assert f"{info['efl']:.3f}"[:5] in line.replace(" ", "")
    assert info["efl"] == pytest.approx(100.0, rel=0.02)
    assert info["f_number"] == pytest.approx(2.8, rel=0.05)
    assert info["entrance_pupil"]["radius"] == pytest.approx(info["efl"] / (2 * info["f_number"]), rel=1e-9)


@pytest.mark.parametrize("path, cli_path", [("image", "image"), ("ghost_2_5", "ghost:2,5")])
def test_trace_equals_polyc_trace(tessar, run_cli, tmp_path, path, cli_path):
    x, y, dx, dy = rays()
    write_csv(tmp_path / "rays.csv", x, y, dx, dy)
    cli = read_csv(run_cli("trace", LENSES / "brendel-tessar.lens", "--rays", tmp_path / "rays.csv",
                           "--path", cli_path))
    out = polyc.trace(tessar, x, y, dx, dy, lambda_nm=587.56, path=path)
    for column in cli:
        if column == "status":
            continue
        np.testing.assert_array_equal(out[column], numbers(cli[column]), err_msg=column)  # %.17g round-trips
    text = [polyc.status_text(s, k) for s, k in zip(out["status"], out["status_surface"])]
    assert text == cli["status"]
    assert "ok" in text


def test_trace_per_ray_wavelength(tessar):
    x, y, dx, dy = rays(8)
    lam = np.linspace(450, 650, 8)
    per_ray = polyc.trace(tessar, x, y, dx, dy, lambda_nm=lam)
    for k in (0, 7):
        one = polyc.trace(tessar, x[k], y[k], dx[k], dy[k], lambda_nm=float(lam[k]))
        assert one["x"].shape == () and per_ray["x"][k] == one["x"]


def test_eval_equals_polyc_eval(tessar, run_cli, tmp_path):
    x, y, dx, dy = rays()
    write_csv(tmp_path / "rays.csv", x, y, dx, dy)
    cli = read_csv(run_cli("eval", LENSES / "brendel-tessar.lens", "--degree", 3, "--rays", tmp_path / "rays.csv"))
    # polyc eval's scene: the image path from the first vertex, every output, double precision.
    m = polyc.compile(tessar, degree=3, paths="image", precision="double", parameterization="vertex",
                      sensor_direction=True, measure="none")
    assert m.paths == ["image"]
    out = m.eval("image", x=x, y=y, dx=dx, dy=dy)
    for column in ("x", "y", "dx", "dy"):
        np.testing.assert_allclose(out[column], numbers(cli[column]), rtol=1e-12, atol=1e-12, err_msg=column)


def test_compile_all_paths_and_accuracy(tessar):
    m = polyc.compile(tessar, degree=3, paths="all", precision="float")
    assert m.paths[0] == "image" and len(m.paths) == 1 + tessar.info()["ghosts"]
    assert "ghost_1_2" in m.paths
    a = m.accuracy("image")
    assert a["method"] == "taylor" and a["measured"] and a["rays"] > 0
    assert 0 < a["rms_error"] <= a["max_error"] < 1.0  # mm, degree 3 over the whole domain
    x, y, dx, dy = rays(256, radius=5.0, field=0.05)
    # Inside the domain the float module follows the exact tracer within its measured error.
    m_vertex = polyc.compile(tessar, degree=5, paths="image", parameterization="vertex", measure="image")
    out = m_vertex.eval("image", x=x.astype(np.float32), y=y, dx=dx, dy=dy)
    assert out["x"].dtype == np.float32
    exact = polyc.trace(tessar, x, y, dx, dy)
    error = np.hypot(out["x"] - exact["x"], out["y"] - exact["y"])
    assert error.max() <= m_vertex.accuracy("image")["max_error"]


def test_sparse_fit_keeps_its_budget_and_matches_the_cli(tessar, run_cli):
    # As `polyc fit --fit-flops 200 --fit-degree 5`: terms chosen to 200 FLOPs per ray from degree 5,
    # the same fit (deterministic for the seed) and the same measured error as the command line.
    m = polyc.compile(tessar, degree=3, paths="image", precision="double", fit="minimax", fit_rays=2000,
                      fit_flops=200, fit_degree=5, fit_seed=3)
    a = m.accuracy("image")
    assert a["method"] == "minimax" and a["rays"] == 2000
    s = m.system("image")
    assert s["exponents"].sum(axis=1).max() > 3  # beyond the Taylor degree
    cli = run_cli("fit", LENSES / "brendel-tessar.lens", "--degree", "3", "--paths", "image", "--fit-rays", "2000",
                  "--fit-flops", "200", "--fit-degree", "5", "--fit-seed", "3")
    row = [line.split() for line in cli.splitlines() if line.startswith("image")][0]
    assert int(row[5]) <= 200
    assert float(row[2]) == pytest.approx(1e3 * a["max_error"], rel=1e-3)
    with pytest.raises(ValueError, match="fit_degree"):
        polyc.compile(tessar, degree=3, paths="image", fit="minimax", fit_flops=200, fit_degree=16)


def test_system_evaluated_in_numpy_equals_eval(tessar):
    m = polyc.compile(tessar, degree=4, paths=["image", "ghost_2_5"], precision="double", measure="none")
    assert m.paths == ["image", "ghost_2_5"]
    x, y, dx, dy = rays(32, radius=5.0, field=0.05)
    for path in m.paths:
        s = m.system(path)
        assert s["inputs"] == m.inputs(path) and s["outputs"] == m.outputs(path)
        physical = np.stack([x, y, dx, dy])
        u = (physical - s["offset"][:, None]) / s["scale"][:, None]
        monomials = np.prod(u[None, :, :] ** s["exponents"][:, :, None], axis=1)  # terms x rays
        values = np.zeros((len(s["outputs"]), len(x)))
        np.add.at(values, s["output"], s["coefficients"][:, None] * monomials)
        out = m.eval(path, x=x, y=y, dx=dx, dy=dy)
        for o, name in enumerate(s["outputs"]):
            np.testing.assert_allclose(out[name], values[o], rtol=1e-10, atol=1e-10, err_msg=f"{path} {name}")


def test_eval_shapes_broadcast_and_keep_the_shape(tessar):
    m = polyc.compile(tessar, degree=3, paths="image", measure="none")
    x = np.linspace(-5, 5, 12, dtype=np.float32).reshape(3, 4)
    out = m.eval("image", x=x, y=0.0, dx=0.0, dy=0.0)
    assert out["x"].shape == (3, 4) and out["x"].dtype == np.float32
    flat = m.eval("image", x=x.ravel(), y=np.zeros(12), dx=np.zeros(12), dy=np.zeros(12))
    np.testing.assert_array_equal(out["x"].ravel(), flat["x"])


def test_numpy_errors_are_clear(tessar):
    m = polyc.compile(tessar, degree=3, paths="image", measure="none")
    z = np.zeros(4)
    with pytest.raises(ValueError, match=r"input shapes do not match: x \(4,\), y \(5,\)"):
        m.eval("image", x=z, y=np.zeros(5), dx=z, dy=z)
    with pytest.raises(TypeError, match="dx: expected real numbers.*complex"):
        m.eval("image", x=z, y=z, dx=z.astype(complex), dy=z)
    with pytest.raises(TypeError, match="x: expected real numbers.*<U"):
        m.eval("image", x=np.array(["a", "b", "c", "d"]), y=z, dx=z, dy=z)
    with pytest.raises(TypeError, match="takes inputs x, y, dx, dy; missing: dy; unknown: dz"):
        m.eval("image", x=z, y=z, dx=z, dz=z)
    with pytest.raises(ValueError, match="ghost_9_9"):
        m.eval("ghost_9_9", x=z, y=z, dx=z, dy=z)
    with pytest.raises(ValueError, match="precision 'half'"):
        polyc.compile(tessar, precision="half")
    with pytest.raises(ValueError, match="unknown light path 'ghost_x'"):
        polyc.trace(tessar, z, z, z, z, path="ghost_x")


def test_broken_lens_raises_with_its_line(tmp_path):
    lines = (LENSES / "brendel-tessar.lens").read_text().splitlines()
    # Line 13: the fifth surface gets a semi-aperture that is not a number.
    assert "semi_aperture 17.3" in lines[12]
    lines[12] = lines[12].replace("semi_aperture 17.3", "semi_aperture wide")
    broken = tmp_path / "broken.lens"
    broken.write_text("\n".join(lines) + "\n")
    with pytest.raises(polyc.LensError, match=r"broken\.lens:13:\d+: error") as e:
        polyc.load_lens(broken)
    assert isinstance(e.value, ValueError)
    with pytest.raises(polyc.LensError, match=r"<mine>:1:\d+: error"):
        polyc.parse_lens("this is not a lens", name="<mine>")
    with pytest.raises(polyc.LensError, match="nonexistent.lens"):
        polyc.load_lens(tmp_path / "nonexistent.lens")


def test_repair_and_focus_equal_the_cli(run_cli):
    crossing = ROOT / "tests/frontend/data/corpus/crossing.zmx"
    # Refused as polyc refuses it, with the hint; loaded with repair=True as `convert --repair`.
    with pytest.raises(polyc.LensError, match=r"crossing\.zmx:\d+:\d+: error: .*--repair"):
        polyc.load_lens(crossing)
    repaired = polyc.load_lens(crossing, repair=True)
    assert any("reduced to" in w for w in repaired.warnings)
    # The CLI's converted lens, parsed again, is the same lens as the module's.
    converted = polyc.parse_lens(run_cli("convert", "--repair", crossing), name="converted.lens")
    assert converted.text().split("\n", 1)[1] == repaired.text().split("\n", 1)[1]
    # focus: the sensor moves to the image of an object at that distance, as `convert --focus`.
    tessar_file = LENSES / "brendel-tessar.lens"
    near = polyc.load_lens(tessar_file, focus="2 m")
    converted = polyc.parse_lens(run_cli("convert", "--focus", "2m", tessar_file), name="converted.lens")
    assert converted.info()["bfd"] == pytest.approx(near.info()["bfd"], rel=1e-12)
    assert converted.text().split("\n", 1)[1] == near.text().split("\n", 1)[1]
    assert polyc.load_lens(tessar_file, focus=2000.0).text() == near.text()
    assert near.text() != polyc.load_lens(tessar_file, focus="infinity").text()
    with pytest.raises(ValueError, match="infinity"):
        polyc.load_lens(tessar_file, focus="near")


def test_parse_lens_equals_load_lens(tessar):
    text = (LENSES / "brendel-tessar.lens").read_text()
    parsed = polyc.parse_lens(text, name="tessar.lens")
    assert parsed.info()["efl"] == tessar.info()["efl"]
    assert parsed.text() == tessar.text()


def test_flare_image(tessar):
    img = polyc.flare(tessar, light_dir=(0.05, 0.03), width=48, height=32, samples=4000, ghosts="2,5,1,3")
    assert img.shape == (32, 48, 3) and img.dtype == np.float64
    assert np.isfinite(img).all() and (img >= 0).all() and img.sum() > 0
    again = polyc.flare(tessar, light_dir=(0.05, 0.03), width=48, height=32, samples=4000, ghosts="2,5,1,3")
    np.testing.assert_array_equal(img, again)  # deterministic for a seed


@pytest.mark.parametrize("method", ["raster", "random"])
def test_flare_equals_polyflare(tessar, polyflare_bin, tmp_path, method):
    # The same inputs as polyflare's options; its EXR holds float32, so the images agree to float32's
    # rounding (measured 4e-12 lux of 8e-5 at most: 5e-8 relative).
    import subprocess

    import OpenEXR

    exr = tmp_path / "flare.exr"
    done = subprocess.run([str(polyflare_bin), str(LENSES / "brendel-tessar.lens"), "--no-direct", "--ghosts", "2,5,1,3",
                           "--light-dir", "0.05,0.03", "--width", "48", "--height", "32", "-n", "4000", "--seed", "7",
                           "--method", method, "--no-png", "-o", str(exr)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    cli = OpenEXR.File(str(exr)).channels()["RGB"].pixels.astype(np.float64)
    img = polyc.flare(tessar, light_dir=(0.05, 0.03), width=48, height=32, samples=4000, ghosts="2,5,1,3", seed=7,
                      method=method)
    assert img.shape == cli.shape == (32, 48, 3) and img.max() > 0
    np.testing.assert_allclose(img, cli, rtol=1e-6, atol=1e-6 * img.max())


def test_flare_field_map(tessar):
    # polyflare --field-map through the same driver: the paths take equisolid field coordinates,
    # the renderer converts the light's direction, and the image is the cosines' up to the two
    # degree-3 truncations (measured 2026-12-18: relative L1 1.0e-3, energy 1 - 2e-5, light 10° off axis).
    kw = dict(light_dir=(0.15, 0.09), width=96, height=64, ghosts="2,5,1,8,6,7", grid=48)
    cosines = polyc.flare(tessar, **kw)
    equisolid = polyc.flare(tessar, field_map="equisolid", **kw)
    assert cosines.sum() > 0
    assert equisolid.sum() == pytest.approx(cosines.sum(), rel=0.01)
    assert np.abs(equisolid - cosines).sum() / cosines.sum() < 0.01
    with pytest.raises(ValueError, match="--field-map 'polar'"):
        polyc.flare(tessar, field_map="polar", **kw)
    with pytest.raises(ValueError, match="fit_flops"):
        polyc.flare(tessar, fit_flops=400, **kw)


def test_flare_clip_surfaces_and_coarse_film(tessar):
    # polyflare's --clip-surfaces, --coarse-film and --coarse-peak. On the tessar the per-ghost
    # choice clips nothing (its phantom rays never land: docs/flare.md), so auto and none agree
    # exactly; every ghost in the coarse film (coarse_peak=1) blurs its edges but keeps its energy.
    kw = dict(light_dir=(0.05, 0.03), width=96, height=64, ghosts="2,5,1,3", grid=32)
    default = polyc.flare(tessar, **kw)
    np.testing.assert_array_equal(polyc.flare(tessar, clip_surfaces="auto", **kw), default)
    np.testing.assert_array_equal(polyc.flare(tessar, clip_surfaces="none", **kw), default)
    fine = polyc.flare(tessar, coarse_film=0, **kw)
    coarse = polyc.flare(tessar, coarse_film=2, coarse_peak=1, **kw)
    assert fine.sum() > 0
    assert coarse.sum() == pytest.approx(fine.sum(), rel=1e-6)
    assert np.abs(coarse - fine).sum() / fine.sum() > 1e-3  # it did draw coarser
    with pytest.raises(ValueError, match="--clip-surfaces: 'x'"):
        polyc.flare(tessar, clip_surfaces="3,x", **kw)
    with pytest.raises(ValueError, match="coarse_film"):
        polyc.flare(tessar, coarse_film=-1, **kw)


def test_eval_names_the_field_inputs_it_misses(tessar):
    # A host that binds by name and passes the cosines to a field-map module is told what to convert.
    m = polyc.compile(tessar, degree=3, paths="image", field_map="equidistant", measure="none")
    x, y, dx, dy = rays(8, radius=5.0, field=0.05)
    with pytest.raises(TypeError, match=r"missing: theta_x, theta_y.*polyc.field_coordinates\('equidistant'"):
        m.eval("image", x=x, y=y, dx=dx, dy=dy)
    a, b = polyc.field_coordinates("equidistant", dx, dy)
    out = m.eval("image", x=x, y=y, theta_x=a, theta_y=b)
    plain = polyc.compile(tessar, degree=3, paths="image", measure="none").eval("image", x=x, y=y, dx=dx, dy=dy)
    np.testing.assert_allclose(out["x"], plain["x"], atol=1e-3)  # mm: two truncations near the axis (2.6e-5)


def test_inputs_are_read_in_place():
    from polyc._arrays import as_inputs

    x = np.arange(8, dtype=np.float32)
    (same,), _ = as_inputs([("x", x)], np.float32)
    assert np.shares_memory(same, x)  # contiguous and of the module's dtype: no copy
    (converted,), _ = as_inputs([("x", x)], np.float64)
    assert converted.dtype == np.float64 and not np.shares_memory(converted, x)


def test_eval_from_many_threads_at_once(tessar):
    from concurrent.futures import ThreadPoolExecutor

    m = polyc.compile(tessar, degree=3, paths=["image", "ghost_1_2"], measure="none")
    x, y, dx, dy = rays(50000, radius=5.0, field=0.05)
    expected = {p: m.eval(p, x=x, y=y, dx=dx, dy=dy) for p in m.paths}
    # eval releases the GIL; the module is stateless, so concurrent calls give the same results.
    with ThreadPoolExecutor(4) as pool:
        jobs = [(p, pool.submit(m.eval, p, x=x, y=y, dx=dx, dy=dy, threads=1)) for p in m.paths * 4]
        for p, job in jobs:
            out = job.result()
            for name in expected[p]:
                np.testing.assert_array_equal(out[name], expected[p][name])


@pytest.mark.parametrize("name", ["tessar.zmx", "tessar.dat", "fx/brendel-tessar.fx"])
def test_imported_formats_load(tessar, name):
    imported = polyc.load_lens(LENSES.parent / "tests/frontend/data" / name)
    # The same Brendel tessar in Zemax and pbrt-v4 form: the same first-order data to the
    # precision those files give the prescription in.
    assert imported.info()["efl"] == pytest.approx(tessar.info()["efl"], rel=2e-3)
    assert len(imported.info()["surfaces"]) == len(tessar.info()["surfaces"])


def test_field_map_inputs_and_host_conversion():
    # A fisheye compiled with stereographic field coordinates (docs/fitting.md): the inputs are named
    # for the map, and fed by polyc.field_coordinates the module follows the exact tracer near the axis.
    fisheye = polyc.load_lens(LENSES / "fisheye-ii.lens")
    m = polyc.compile(fisheye, degree=7, paths="image", precision="double", parameterization="vertex",
                      field_map="stereographic", measure="none")
    assert m.inputs("image")[:4] == ["x", "y", "stereo_x", "stereo_y"]
    x, y, dx, dy = rays(64, radius=1.0, field=0.02)
    a, b = polyc.field_coordinates("stereographic", dx, dy)
    np.testing.assert_allclose(np.hypot(a, b), 2 * np.tan(np.arcsin(np.hypot(dx, dy)) / 2), rtol=1e-12)
    out = m.eval("image", x=x, y=y, stereo_x=a, stereo_y=b)
    exact = polyc.trace(fisheye, x, y, dx, dy)
    assert np.hypot(out["x"] - exact["x"], out["y"] - exact["y"]).max() < 1e-3  # mm, near the axis
    with pytest.raises(ValueError, match="field_map 'polar'"):
        polyc.field_coordinates("polar", dx, dy)
    with pytest.raises(Exception, match="unknown field map 'polar'"):
        polyc.compile(fisheye, degree=3, paths="image", field_map="polar")
