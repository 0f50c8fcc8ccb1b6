"""polyc: polynomial optics (Hullin, Hanika & Heidrich 2012) compiled with LLVM.

Load a lens, trace rays exactly, compile its light paths to machine code in memory and evaluate
them on NumPy arrays, read back the polynomials, build the lens's camera (sensor and aperture
point to the ray into the lens), render a lens flare. docs/python.md is the
reference; every function says what it returns in its docstring.
"""

import os as _os

import numpy as _np

from . import _polyc
from ._arrays import as_inputs as _as_inputs, reshape_outputs as _reshape
from ._polyc import Camera, CompileError, Lens, LensError, Module, status_text

__all__ = [
    "Lens", "Module", "Camera", "LensError", "CompileError", "load_lens", "parse_lens", "trace", "compile",
    "camera", "flare", "status_text",
]
__version__ = "0.1.0"


def _focus_text(focus):
    # None: the file's own sensor; a number: mm in front of the first vertex; or polyc's text.
    if focus is None:
        return ""
    if isinstance(focus, str):
        return focus
    return repr(float(focus))


def load_lens(path, format="", *, repair=False, focus=None):
    """Load a lens file: .lens (the DSL), .fx, .dat (pbrt-v4), .zmx (Zemax); `format` when the
    extension does not tell. Raises LensError with FILE:LINE:COL on a malformed file.
    `repair=True` clamps semi-apertures the geometry does not allow, with a warning each (polyc
    --repair); `focus` ("infinity", "2 m", or a distance in mm) places the sensor at the image of
    an object that far in front of the first vertex (polyc --focus)."""
    return _polyc._load_lens(_os.fspath(path), format, repair, _focus_text(focus))


def parse_lens(text, name="<string>", format="", *, repair=False, focus=None):
    """The same from text; `name` is used in messages and, with format "", chooses the format
    by its extension (no extension: the DSL)."""
    return _polyc._parse_lens(text, name, format, repair, _focus_text(focus))


def trace(lens, x, y, dx, dy, lambda_nm=587.56, path="image", *, zoom=0, input_plane=0.0, threads=0):
    """Exact sequential ray tracing along a light path, as `polyc trace --path PATH`.

    Rays start at the first vertex plane (or `input_plane` mm in front of it): position x, y (mm)
    and direction cosines dx, dy. `lambda_nm` is one wavelength or one per ray. `path`: "image",
    "ghost_I_J" or "ghost:I,J". Returns a dict of float64 arrays x, y, dx, dy (at the sensor), T
    (Fresnel transmittance), stopK_x, stopK_y (each pass of the stop), and int32 arrays "status"
    (0 ok; status_text(status, status_surface) gives the command line's text) and
    "status_surface" (the 1-based surface concerned, 0 for none). Rays that cannot continue are nan.
    """
    named = [("x", x), ("y", y), ("dx", dx), ("dy", dy)]
    per_ray_lambda = _np.ndim(lambda_nm) > 0
    if per_ray_lambda:
        named.append(("lambda_nm", lambda_nm))
    arrays, shape = _as_inputs(named, _np.float64)
    lam = arrays[4] if per_ray_lambda else None
    fixed = 587.56 if per_ray_lambda else float(lambda_nm)
    out = _polyc._trace(lens, *arrays[:4], lam, fixed, str(path), int(zoom), float(input_plane), int(threads))
    return _reshape(out, shape)


def compile(lens, degree=3, paths="all", precision="float", fit=None, *, lambda_nm=None, band=None,
            parameterization=None, zoom=None, sensor_direction=None, measure="auto", measure_rays=2000,
            fit_rays=20000, fit_paths="image", fit_flops=0, fit_degree=None, fit_seed=1, threads=2,
            field_map=None, fit_plane="entrance"):
    """Run the pipeline on a lens and JIT-compile its light paths; returns a polyc.Module.

    paths: "all" (the image path and every two-bounce ghost), "image", "ghosts", one name, or a
    list of names ("image", "ghost_I_J"). precision: "float" or "double" (the dtype eval reads and
    returns). fit: None (Taylor), "lsq" or "minimax" (fitted to exact traces over the domain; the
    image path, or every path with fit_paths="all"), "taylor" (measure every path on fit_rays).
    Every path carries its measured accuracy (measure: auto | all | image | none, as `polyc
    compile --measure`). The scene options override the lens file's: lambda_nm, band=(MIN, MAX)
    (the wavelength becomes the input "lambda"), parameterization ("pupil" or "vertex"), zoom
    (position name or index), sensor_direction (also output dx, dy). fit_flops > 0: a sparse fit, its
    terms chosen to at most that many FLOPs per ray from every mirror-symmetric monomial to
    fit_degree (default 11), as `--fit-flops`; without it fit_degree fits the whole symmetric basis
    to that degree. fit_seed: the rays, and so the fit, are the same for a seed. field_map ("cosines",
    "equidistant", "stereographic", "equisolid" or "auto": the direction inputs, field-angle
    coordinates for fisheyes; polyc.field_coordinates converts directions to them). fit_plane:
    "entrance" or "stop" (a fit's position inputs stop_x, stop_y on the aperture stop)."""
    if isinstance(paths, (list, tuple)):
        paths = [str(p) for p in paths]
    if zoom is not None:
        zoom = str(zoom)
    if band is not None:
        band = (float(band[0]), float(band[1]))
    return _polyc._compile(lens, int(degree), paths, str(precision), fit, lambda_nm, band, parameterization, zoom,
                           sensor_direction, str(measure), int(measure_rays), int(fit_rays), str(fit_paths),
                           int(fit_flops), None if fit_degree is None else int(fit_degree), int(fit_seed),
                           int(threads), field_map, str(fit_plane))


def field_coordinates(field_map, dx, dy):
    """The field coordinates (a, b) = g(theta) / sin(theta) * (dx, dy) a module compiled with
    `field_map` takes in place of the direction cosines dx, dy (forward rays, dx^2 + dy^2 <= 1):
    g = sin (cosines), theta (equidistant: theta_x, theta_y), 2 tan(theta/2) (stereographic:
    stereo_x, stereo_y), 2 sin(theta/2) (equisolid: equisolid_x, equisolid_y); as polyc.h's
    polyc_field_coordinates."""
    dx = _np.asarray(dx, dtype=float)
    dy = _np.asarray(dy, dtype=float)
    s2 = dx * dx + dy * dy
    s = _np.sqrt(s2)
    c = _np.sqrt(_np.clip(1.0 - s2, 0.0, None))
    if field_map == "cosines":
        k = _np.ones_like(s)
    elif field_map == "equidistant":
        k = _np.where(s < 1e-8, 1.0 + s2 / 6.0, _np.arctan2(s, c) / _np.where(s < 1e-8, 1.0, s))
    elif field_map == "stereographic":
        k = 2.0 / (1.0 + c)
    elif field_map == "equisolid":
        k = _np.sqrt(2.0 / (1.0 + c))
    else:
        raise ValueError(f"field_map '{field_map}': expected 'cosines', 'equidistant', 'stereographic' or 'equisolid'")
    return k * dx, k * dy


def _module_eval(self, path, *, threads=0, **inputs):
    """Evaluate a compiled path on rays given by name: x, y, dx, dy (mm and direction cosines at
    the entrance plane) and, when the path has them, lambda (nm; `lambda_nm` is accepted too) and
    zoom. Arrays of one shape (or scalars), converted to the module's dtype only when they are not
    already (float32 arrays are read in place by a float module). Returns a dict of output arrays
    of that shape: x, y (sensor, mm), stopK_x, stopK_y, T, ..."""
    if "lambda_nm" in inputs:
        inputs["lambda"] = inputs.pop("lambda_nm")
    names = self.inputs(path)
    missing = [n for n in names if n not in inputs]
    unknown = [n for n in inputs if n not in names]
    if missing or unknown:
        hint = ""
        field = {"theta_x": "equidistant", "stereo_x": "stereographic", "equisolid_x": "equisolid"}
        if len(names) > 2 and names[2] in field and ("dx" in unknown or "dy" in unknown):
            hint = (f" (compiled with field_map='{field[names[2]]}': convert the directions with "
                    f"polyc.field_coordinates('{field[names[2]]}', dx, dy))")
        elif "stop_x" in missing and ("x" in unknown or "y" in unknown):
            hint = " (a fit on the stop plane: stop_x, stop_y are the ray's position on the aperture stop, mm)"
        raise TypeError(
            f"path '{path}' takes inputs {', '.join(names)}"
            + (f"; missing: {', '.join(missing)}" if missing else "")
            + (f"; unknown: {', '.join(unknown)}" if unknown else "")
            + hint
        )
    arrays, shape = _as_inputs([(n, inputs[n]) for n in names], _np.dtype(self.dtype))
    return _reshape(self._eval(path, arrays, int(threads)), shape)


Module.eval = _module_eval


def flare(lens, light_dir=(0.05, 0.03), width=512, height=None, samples=10**5, *, degree=3, ghosts="all",
          direct=False, spectrum="blackbody:6500", light_distance=0.0, illuminance=1.0, fit=None,
          sensor_width=None, iris_radius=None, seed=1, threads=0, method="raster", grid=128, field_map="cosines",
          fit_flops=0, fit_degree=11, clip_surfaces=None, coarse_film=8.0, coarse_peak=1e-5):
    """Render the lens flare of a point light as polyflare does; returns a float64 array of shape
    (height, width, 3): linear Rec.709 RGB whose luminance is sensor illuminance in lux.

    light_dir: direction (dx, dy) of the light's rays. samples: rays per light path. ghosts: "all",
    "none" or "I,J[,I,J...]"; direct=True adds the image path (the light's bokeh). height: from the
    sensor's aspect when None. spectrum: blackbody:K, mono:NM, table:NM=W,..., lines:NM=W,...
    method: "raster" (polyflare's default: a grid of `grid` x `grid` cells per path drawn as
    polygons, noise-free) or "random" (`samples` stratified rays per path splatted). fit: None
    (Taylor), "lsq" or "minimax" (every path fitted to exact traces); fit_flops > 0 makes the fits
    sparse, at most that many FLOPs per ray from the monomials to fit_degree (polyflare
    --fit-flops). field_map: the paths' direction inputs, "cosines" or field-angle coordinates
    ("equidistant", "stereographic", "equisolid", "auto"; polyflare --field-map); the renderer
    converts the light's direction, so the image is the same up to the polynomials' accuracy.
    clip_surfaces: validity clipping (polyflare --clip-surfaces): None (the default: "auto", or
    "none" with fit), "none", "all", "auto" (per ghost, where exact tracing loses the rays its
    polynomial lands) or 1-based surfaces "K,K,...". coarse_film, coarse_peak: ghosts dimmer than
    coarse_peak x the light's illuminance whose cells are at least coarse_film pixels a side are
    drawn into a coarser film (polyflare --coarse-film, --coarse-peak; coarse_film=0: off)."""
    dx, dy = light_dir
    return _polyc._flare(lens, (float(dx), float(dy)), int(width), None if height is None else int(height),
                         int(samples), int(degree), str(ghosts), bool(direct), str(spectrum), float(light_distance),
                         float(illuminance), fit, sensor_width, iris_radius, int(seed), int(threads), str(method),
                         int(grid), str(field_map), int(fit_flops), int(fit_degree),
                         None if clip_surfaces is None else str(clip_surfaces), float(coarse_film), float(coarse_peak))


def camera(lens, degree=5, fit=None, precision=None, *, focus_shift=0.0, focus_range=None, lambda_nm=None,
           band=None, zoom=None, exact=False, fit_samples=0, front="auto", domain="auto", aperture_degree=0,
           fit_apertures=False, fit_flops=0, fit_degree=11):
    """The lens's camera (paper sec. 5, docs/camera.md): for a point on the sensor and a point on
    the aperture stop, the ray into the lens and its weight. Returns a polyc.Camera.

    By default the camera polynomial of `degree` in (x_sensor, y_sensor, u, v), built without
    iteration and JIT-compiled; fit "minimax" or "lsq" refits it to the exact inverse over the
    whole sensor x aperture disk (`fit_samples` training samples, 0: 4 per coefficient + 200).
    exact=True solves every sample by Newton on the exact tracer instead (float64, 1-8 k samples
    per second and core). precision: "float" (default) or "double" for the polynomial; the exact
    inverse is "double". focus_shift: the sensor moved that many mm along the axis from the lens's
    sensor plane (> 0: away from the lens); focus_range=R makes the shift an input of sample()
    over focus_shift +- R (refocus without rebuilding). A lens loaded with load_lens(...,
    focus=DISTANCE) has its sensor placed already. lambda_nm: the wavelength (default 587.56, as
    `polyc camera`); band=(MIN, MAX) makes it an input of sample(). zoom: position name or index.
    front: "vertex" (the polynomial gives the ray at the first vertex plane), "surface" (at its hit
    on the first surface, stereographic direction: finite for a fisheye) or "auto" (surface when
    the lens's image circle is smaller than the frame); domain: "frame", "circle" (the image
    circle; outside, status outside-image-circle) or "auto". sample() returns the vertex-plane
    ray either way. aperture_degree: the degree of the aperture outputs (the vignetting test; 0:
    the camera's); fit_apertures=True (with fit) refits them too, over the solved samples that are
    ok or vignetted. fit_flops=B (with fit) makes the fit sparse: the terms of the ray, T and weight
    chosen from every mirror-symmetric monomial to fit_degree (default 11) by orthogonal matching
    pursuit per FLOP, so that the whole camera costs at most B FLOPs per ray (docs/camera.md).
    """
    if int(fit_flops) < 0:
        raise ValueError("fit_flops must be >= 0 (0: no sparse fit)")
    if precision is None:
        precision = "double" if exact else "float"
    if zoom is not None:
        zoom = str(zoom)
    if band is not None:
        if lambda_nm is not None:
            raise ValueError("give lambda_nm (a fixed wavelength) or band=(MIN, MAX) (the wavelength an input), not both")
        band = (float(band[0]), float(band[1]))
    lam = 587.56 if lambda_nm is None else float(lambda_nm)
    return _polyc._camera(lens, int(degree), fit, str(precision), float(focus_shift),
                          None if focus_range is None else float(focus_range), lam, band, zoom, bool(exact),
                          int(fit_samples), str(front), str(domain), int(aperture_degree), bool(fit_apertures),
                          int(fit_flops), int(fit_degree))


def _camera_sample(self, x_sensor, y_sensor, u, v, lambda_nm=None, *, focus_shift=None, threads=0):
    """The camera rays of samples (x_sensor, y_sensor) on the sensor (mm) and (u, v) on the stop
    (a fraction of its radius, u^2 + v^2 <= 1): arrays of one shape or scalars, broadcast.
    lambda_nm (nm) is required when the camera was built with a band and must be the camera's
    wavelength (or None) otherwise; focus_shift likewise with focus_range. Returns a dict of
    arrays of that shape, the columns of `polyc camera`'s OUT.csv: x, y, dx, dy (the ray at the
    first vertex plane travelling into the lens, as polyc.trace takes it), weight (0 unless ok),
    T (Fresnel transmittance), and int32 status (0 ok, 1 vignetted, 2 outside-aperture,
    3 no-solution, 4 bad-input), status_surface (1-based, 0 for none) and status_reason (for
    no-solution: the polyc.trace status of the last tried ray); status_text(rays) gives the text."""
    named = [("x_sensor", x_sensor), ("y_sensor", y_sensor), ("u", u), ("v", v)]
    band = self.band
    if band is not None:
        if lambda_nm is None:
            raise ValueError(f"this camera takes the wavelength as an input (band {band[0]:g}..{band[1]:g} nm): "
                             "pass lambda_nm")
        named.append(("lambda_nm", lambda_nm))
    elif lambda_nm is not None and not _np.all(_np.asarray(lambda_nm) == self.lambda_nm):
        raise ValueError(f"this camera is built for {self.lambda_nm:g} nm; build it with band=(MIN, MAX) "
                         "to vary the wavelength")
    if self.focus_range is not None:
        named.append(("focus_shift", self.focus_shift if focus_shift is None else focus_shift))
    elif focus_shift is not None and not _np.all(_np.asarray(focus_shift) == self.focus_shift):
        raise ValueError(f"this camera's sensor is fixed at focus_shift={self.focus_shift:g} mm; build it with "
                         "focus_range=R to vary it")
    arrays, shape = _as_inputs(named, _np.dtype(self.dtype))
    return _reshape(self._sample(arrays, int(threads)), shape)


def _camera_status_text(self, rays):
    """The command line's status texts of sample()'s result (ok, vignetted:K, outside-aperture,
    no-solution[:REASON], bad-input, outside-image-circle): a NumPy array of str of the rays' shape."""
    status, surface, reason = (_np.asarray(rays[k]) for k in ("status", "status_surface", "status_reason"))
    text = [_polyc._camera_status_text(int(s), int(k), int(r))
            for s, k, r in zip(status.ravel(), surface.ravel(), reason.ravel())]
    return _np.array(text, dtype=str).reshape(status.shape)


Camera.sample = _camera_sample
Camera.status_text = _camera_status_text
