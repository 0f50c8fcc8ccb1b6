"""polyc: polynomial optics (Hullin, Hanika & Heidrich 2012) compiled with LLVM.

Load a lens, trace rays exactly, compile its light paths to machine code in memory and evaluate
them on NumPy arrays, read back the polynomials, render a lens flare. docs/python.md is the
reference; every function says what it returns in its docstring.
"""

import os as _os

import numpy as _np

from . import _polyc
from ._arrays import as_inputs as _as_inputs, reshape_outputs as _reshape
from ._polyc import CompileError, Lens, LensError, Module, status_text

__all__ = [
    "Lens", "Module", "LensError", "CompileError", "load_lens", "parse_lens", "trace", "compile",
    "flare", "status_text",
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
            fit_rays=20000, fit_paths="image", threads=2):
    """Run the pipeline on a lens and JIT-compile its light paths; returns a polyc.Module.

    paths: "all" (the image path and every two-bounce ghost), "image", "ghosts", one name, or a
    list of names ("image", "ghost_I_J"). precision: "float" or "double" (the dtype eval reads and
    returns). fit: None (Taylor), "lsq" or "minimax" (fitted to exact traces over the domain; the
    image path, or every path with fit_paths="all"), "taylor" (measure every path on fit_rays).
    Every path carries its measured accuracy (measure: auto | all | image | none, as `polyc
    compile --measure`). The scene options override the lens file's: lambda_nm, band=(MIN, MAX)
    (the wavelength becomes the input "lambda"), parameterization ("pupil" or "vertex"), zoom
    (position name or index), sensor_direction (also output dx, dy)."""
    if isinstance(paths, (list, tuple)):
        paths = [str(p) for p in paths]
    if zoom is not None:
        zoom = str(zoom)
    if band is not None:
        band = (float(band[0]), float(band[1]))
    return _polyc._compile(lens, int(degree), paths, str(precision), fit, lambda_nm, band, parameterization, zoom,
                           sensor_direction, str(measure), int(measure_rays), int(fit_rays), str(fit_paths),
                           int(threads))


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
        raise TypeError(
            f"path '{path}' takes inputs {', '.join(names)}"
            + (f"; missing: {', '.join(missing)}" if missing else "")
            + (f"; unknown: {', '.join(unknown)}" if unknown else "")
        )
    arrays, shape = _as_inputs([(n, inputs[n]) for n in names], _np.dtype(self.dtype))
    return _reshape(self._eval(path, arrays, int(threads)), shape)


Module.eval = _module_eval


def flare(lens, light_dir=(0.05, 0.03), width=512, height=None, samples=10**5, *, degree=3, ghosts="all",
          direct=False, spectrum="blackbody:6500", light_distance=0.0, illuminance=1.0, fit=None,
          sensor_width=None, iris_radius=None, seed=1, threads=0):
    """Render the lens flare of a point light as polyflare does; returns a float64 array of shape
    (height, width, 3): linear Rec.709 RGB whose luminance is sensor illuminance in lux.

    light_dir: direction (dx, dy) of the light's rays. samples: rays per light path. ghosts: "all",
    "none" or "I,J[,I,J...]"; direct=True adds the image path (the light's bokeh). height: from the
    sensor's aspect when None. spectrum: blackbody:K, mono:NM, table:NM=W,..., lines:NM=W,..."""
    dx, dy = light_dir
    return _polyc._flare(lens, (float(dx), float(dy)), int(width), None if height is None else int(height),
                         int(samples), int(degree), str(ghosts), bool(direct), str(spectrum), float(light_distance),
                         float(illuminance), fit, sensor_width, iris_radius, int(seed), int(threads))


# polyc.camera(lens, degree=5, fit="minimax", focus=2000.0) and Camera.sample (the camera path of
# issue #16) go here, bound in python/src/camera.cpp next to the camera API of compiler/.
