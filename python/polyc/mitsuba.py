"""polyc.mitsuba: a Mitsuba 3 sensor that looks through a real lens (docs/mitsuba.md).

    import polyc.mitsuba            # finds a libLLVM for Dr.Jit, imports mitsuba
    import mitsuba as mi
    mi.set_variant("llvm_ad_rgb")
    polyc.mitsuba.register()        # the sensor "polyc" for the current variant
    sensor = mi.load_dict({"type": "polyc", "lens": "lenses/double-gauss.lens", "focus_distance": 2.0, ...})

`sample_ray` maps the film sample to a point on the lens's sensor and the aperture sample to a
point on the stop, and evaluates the camera polynomial (Camera.system(), docs/camera.md) with
Dr.Jit arithmetic: in the JIT variants the polynomial becomes part of Mitsuba's own kernel (and
of its derivatives); in scalar variants the same code runs on Python floats. `exact=True` solves
every sample with polyc's exact inverse on the host instead, for reference.

Frames: the lens's first vertex sits at the sensor's origin, the optical axis along +z of
`to_world` (Mitsuba's camera convention: +z forward, +y up, +x left) and the image comes out
upright, as a camera shows it. Lengths in the scene are `mm_per_unit` mm each (default 1000: the
scene in metres); the lens works in mm.
"""

import glob as _glob
import math as _math
import os as _os
import re as _re

import numpy as _np

import polyc as _polyc

# Dr.Jit's LLVM back end needs a libLLVM newer than Debian 12's default 15 (its kernels abort with
# "Cannot select: fminimum" on 15); Debian 12 ships libllvm19. Dr.Jit reads DRJIT_LIBLLVM_PATH
# when its LLVM back end starts (first use), so setting it before that is enough.
_LLVM_CANDIDATES = [
    "/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1", "/usr/lib/x86_64-linux-gnu/libLLVM-19.so",
    "/usr/lib/llvm-19/lib/libLLVM.so.19.1", "/usr/lib/aarch64-linux-gnu/libLLVM.so.19.1",
]


def find_libllvm():
    """The libLLVM Dr.Jit should use: DRJIT_LIBLLVM_PATH when set, else libLLVM 19 (Debian 12's
    libllvm19 package) or a newer one found in the usual places; None when there is none."""
    if _os.environ.get("DRJIT_LIBLLVM_PATH"):
        return _os.environ["DRJIT_LIBLLVM_PATH"]
    for path in _LLVM_CANDIDATES:
        if _os.path.exists(path):
            return path
    newer = []
    for path in _glob.glob("/usr/lib/*-linux-gnu/libLLVM.so.*") + _glob.glob("/usr/lib/llvm-*/lib/libLLVM.so.*"):
        m = _re.search(r"libLLVM\.so\.(\d+)", path)
        if m and int(m.group(1)) >= 19:
            newer.append((int(m.group(1)), path))
    return max(newer)[1] if newer else None


_LIBLLVM = find_libllvm()
if _LIBLLVM and not _os.environ.get("DRJIT_LIBLLVM_PATH"):
    _os.environ["DRJIT_LIBLLVM_PATH"] = _LIBLLVM

import drjit as dr  # noqa: E402  (after DRJIT_LIBLLVM_PATH)
import mitsuba as mi  # noqa: E402

__all__ = ["register", "find_libllvm", "PolynomialEvaluator"]


def _check_llvm_variant():
    variant = mi.variant() or ""
    if variant.startswith("llvm_") and not _LIBLLVM:
        raise RuntimeError(
            f"Mitsuba's {variant} variant needs libLLVM 19 for Dr.Jit (Debian 12's LLVM 15 aborts in its "
            "kernels): apt-get install libllvm19 (scripts/install-deps.sh), or set DRJIT_LIBLLVM_PATH to a "
            "libLLVM.so of version 19 or newer before importing polyc.mitsuba")


class PolynomialEvaluator:
    """A polynomial system (Camera.system() or Module.system()) as a Python function of straight-line
    arithmetic, compiled once: it evaluates whatever supports + and *, so mi.Float in the JIT
    variants (the expression joins the caller's kernel, and its derivatives), Python floats in
    scalar variants, NumPy arrays too. Each monomial is one product of a smaller one and an input
    (shared by every output), each term one multiply-add; coefficients are constants of the
    kernel (repr: every digit of the float64)."""

    def __init__(self, system, outputs=None):
        self.inputs = list(system["inputs"])
        names = list(system["outputs"])
        self.outputs = names if outputs is None else list(outputs)
        unknown = [o for o in self.outputs if o not in names]
        if unknown:
            raise ValueError(f"the system has no output {', '.join(unknown)} (it has {', '.join(names)})")
        exponents = _np.asarray(system["exponents"])
        coefficients = _np.asarray(system["coefficients"], dtype=_np.float64)
        begin = _np.asarray(system["output_begin"])
        n = len(self.inputs)
        lines = [f"def evaluate({', '.join(f'p{i}' for i in range(n))}):"]
        for i, (offset, scale) in enumerate(zip(system["offset"], system["scale"])):
            lines.append(f"    u{i} = (p{i} - {float(offset)!r}) * {1.0 / float(scale)!r}")
        index = {(0,) * n: None}

        def monomial(e):
            if e not in index:
                i = next(k for k, p in enumerate(e) if p > 0)
                parent = monomial(e[:i] + (e[i] - 1,) + e[i + 1:])
                name = f"m{len(index)}"
                lines.append(f"    {name} = {f'u{i}' if parent is None else f'{parent} * u{i}'}")
                index[e] = name
            return index[e]

        results = []
        for k, name in enumerate(self.outputs):
            o = names.index(name)
            constant, sums = 0.0, []
            for t in range(begin[o], begin[o + 1]):
                c = float(coefficients[t])
                if c == 0.0:
                    continue
                m = monomial(tuple(int(a) for a in exponents[t]))
                if m is None:
                    constant += c
                else:
                    sums.append(f"{m} * {c!r}")
            lines.append(f"    o{k} = {' + '.join(sums + [repr(constant)])}")
            results.append(f"o{k}")
        lines.append(f"    return ({', '.join(results)},)")
        self.source = "\n".join(lines)
        scope = {}
        exec(compile(self.source, f"<polyc system {system.get('name', '')}>", "exec"), scope)
        self._function = scope["evaluate"]

    def __call__(self, *physical):
        """The outputs (a dict by name) at the physical inputs, in the system's input order."""
        if len(physical) != len(self.inputs):
            raise TypeError(f"the system takes {len(self.inputs)} inputs ({', '.join(self.inputs)})")
        return dict(zip(self.outputs, self._function(*physical)))


def _parameter(props, name, default):
    return props[name] if name in props else default


def _sensor_class():
    class PolycSensor(mi.Sensor):
        """The sensor "polyc" (docs/mitsuba.md has the parameters)."""

        def __init__(self, props):
            super().__init__(props)
            _check_llvm_variant()
            variant = mi.variant()
            if "polarized" in variant:
                raise ValueError(f"polyc sensor: polarized variants ({variant}) are not supported")
            if "lens" not in props:
                raise ValueError("polyc sensor: the parameter 'lens' (a lens file: .lens, .fx, .dat, .zmx) is required")
            # As Mitsuba's own file parameters: relative to the scene file's folder when loaded from one.
            resolver = mi.file_resolver() if hasattr(mi, "file_resolver") else mi.Thread.thread().file_resolver()
            self.lens_path = str(resolver.resolve(str(props["lens"])))
            self.degree = int(_parameter(props, "degree", 5))
            fit = str(_parameter(props, "fit", "minimax"))
            if fit not in ("minimax", "lsq", "taylor"):
                raise ValueError(f"polyc sensor: fit '{fit}': expected 'minimax', 'lsq' or 'taylor'")
            self.fit = None if fit == "taylor" else fit
            self.exact = bool(_parameter(props, "exact", False))
            self.mm_per_unit = float(_parameter(props, "mm_per_unit", 1000.0))
            if not self.mm_per_unit > 0:
                raise ValueError("polyc sensor: mm_per_unit must be > 0 (mm per scene unit; 1000: a scene in metres)")
            self.relative_illumination = bool(_parameter(props, "relative_illumination", True))
            focus = _parameter(props, "focus_distance", None)
            self.focus_distance = focus
            focus_mm = None
            if focus is not None:
                if isinstance(focus, str):
                    focus_mm = focus  # "infinity" or polyc's own length text ("2 m")
                else:
                    if not float(focus) > 0:
                        raise ValueError("polyc sensor: focus_distance must be > 0 scene units (or 'infinity')")
                    focus_mm = float(focus) * self.mm_per_unit
            spectral = mi.is_spectral
            self.dispersion = spectral and bool(_parameter(props, "dispersion", True))
            lambda_nm = float(_parameter(props, "lambda_nm", 587.56))

            lens = _polyc.load_lens(self.lens_path, focus=focus_mm)
            film = self.film()
            size = film.size()
            self.film_size = (int(size[0]), int(size[1]))
            self.crop_size = tuple(int(a) for a in film.crop_size())
            self.crop_offset = tuple(int(a) for a in film.crop_offset())
            info = lens.info()
            width = float(_parameter(props, "sensor_width", info["sensor"]["width"]))
            if not width > 0:
                raise ValueError("polyc sensor: sensor_width must be > 0 mm")
            height = width * self.film_size[1] / self.film_size[0]
            if (width, height) != (info["sensor"]["width"], info["sensor"]["height"]):
                # The camera polynomial is built (and fitted) over the lens's sensor: give it this one.
                text, count = _re.subn(r"(?m)^(\s*)sensor\s+[^\n]*$", rf"\g<1>sensor {width!r} x {height!r}",
                                       lens.text(), count=1)
                if count != 1:
                    raise ValueError(f"{self.lens_path}: no sensor line in the lens's text to resize")
                lens = _polyc.parse_lens(text, name=self.lens_path, focus=focus_mm)
            self.lens = lens
            self.sensor_size = (width, height)
            lens_f_number = float(info["f_number"])
            f_number = _parameter(props, "f_number", None)
            self.f_number = lens_f_number if f_number is None else float(f_number)
            if self.f_number < lens_f_number * (1 - 1e-9):
                raise ValueError(f"polyc sensor: f_number {self.f_number:g} is wider than the lens's stop allows "
                                 f"(f/{lens_f_number:.3g}): give f_number >= {lens_f_number:.3g}")
            # Stopping down scales the stop disk (the f-number goes as 1 / the pupil's radius).
            self.aperture_scale = lens_f_number / self.f_number
            # The kernel below reads the vertex-plane outputs (x, y, dx, dy): no surface front here.
            kwargs = dict(degree=self.degree, front="vertex", domain="frame")
            if self.dispersion:
                kwargs["band"] = (360.0, 830.0)  # Mitsuba's spectral range
            else:
                kwargs["lambda_nm"] = lambda_nm
            if self.exact:
                self.camera = _polyc.camera(lens, exact=True, **kwargs)
            else:
                self.camera = _polyc.camera(lens, fit=self.fit, precision="double", **kwargs)
            self.system = self.camera.system()
            self.apertures = list(self.system["aperture_outputs"])
            self.evaluate = PolynomialEvaluator(self.system, ["x", "y", "dx", "dy", "weight"] + self.apertures)
            self.m_needs_sample_3 = True
            self.axis_weight = self._axis_weight()
            if not self.axis_weight > 0:
                raise ValueError(f"{self.lens_path}: no light reaches the sensor's centre through this lens")

        def _axis_weight(self):
            # E/L at the sensor's centre for this aperture: the mean weight over the (scaled) stop disk,
            # on a polar grid; the normalization that makes the centre pixel read the scene's radiance.
            n = 64
            r = _np.sqrt((_np.arange(n) + 0.5) / n) * self.aperture_scale
            phi = 2 * _np.pi * (_np.arange(n) + 0.5) / n
            u = (r[:, None] * _np.cos(phi[None, :])).ravel()
            v = (r[:, None] * _np.sin(phi[None, :])).ravel()
            lam = 550.0 if self.dispersion else None
            rays = self.camera.sample(0.0, 0.0, u, v, lambda_nm=lam)
            return float(_np.mean(rays["weight"]))

        def _rays_exact(self, xs, ys, u, v, lam):
            # The exact inverse on the host (polyc, float64): the samples leave the kernel here.
            # sample() gives the direction into the lens; the polynomial's (and ours) is towards the scene.
            if isinstance(xs, float):
                rays = self.camera.sample(xs, ys, u, v, lambda_nm=lam)
                x, y, dx, dy, weight = (float(rays[k][()]) for k in ("x", "y", "dx", "dy", "weight"))
                return x, y, -dx, -dy, weight, bool(rays["status"][()] == 0)
            arrays = [_np.asarray(a, dtype=_np.float64) for a in (xs, ys, u, v)]
            rays = self.camera.sample(*arrays, lambda_nm=None if lam is None else _np.asarray(lam, _np.float64))
            F = mi.Float
            return (F(rays["x"]), F(rays["y"]), F(-rays["dx"]), F(-rays["dy"]), F(rays["weight"]),
                    mi.Bool(rays["status"] == 0))

        def _rays_polynomial(self, xs, ys, u, v, lam):
            inputs = [xs, ys, u, v] + ([lam] if lam is not None else [])
            out = self.evaluate(*inputs)
            valid = mi.Bool(True)
            for name in self.apertures:
                valid &= out[name] <= 1.0
            valid &= out["weight"] > 0.0
            return out["x"], out["y"], out["dx"], out["dy"], out["weight"], valid

        def sample_ray(self, time, wavelength_sample, position_sample, aperture_sample, active=True):
            if mi.is_spectral:
                wavelengths, wav_weight = self.sample_wavelengths(dr.zeros(mi.SurfaceInteraction3f),
                                                                  wavelength_sample, active)
            else:
                wavelengths, wav_weight = [], mi.Spectrum(1.0)
            # Film sample → sensor point (mm): the image is upright, so the sensor's x runs against
            # the film's columns and its y along the film's rows (the lens inverts).
            px = (self.crop_offset[0] + position_sample.x * self.crop_size[0]) / self.film_size[0]
            py = (self.crop_offset[1] + position_sample.y * self.crop_size[1]) / self.film_size[1]
            xs = (0.5 - px) * self.sensor_size[0]
            ys = (py - 0.5) * self.sensor_size[1]
            disk = mi.warp.square_to_uniform_disk_concentric(aperture_sample)
            u, v = disk.x * self.aperture_scale, disk.y * self.aperture_scale
            lam = wavelengths[0] if self.dispersion else None
            trace = self._rays_exact if self.exact else self._rays_polynomial
            x, y, dx, dy, weight, valid = trace(xs, ys, u, v, lam)
            dz2 = 1.0 - dx * dx - dy * dy
            valid &= dz2 > 0.0
            # Lens frame (z along the light into the lens) → camera frame (z forward, x left).
            origin = mi.Point3f(-x, y, 0.0) * (1.0 / self.mm_per_unit)
            direction = mi.Vector3f(-dx, dy, dr.sqrt(dr.maximum(dz2, 0.0)))
            to_world = self.world_transform()
            ray = mi.Ray3f(to_world @ origin, dr.normalize(to_world @ direction))
            ray.time = time
            if mi.is_spectral:
                ray.wavelengths = wavelengths
            w = weight * (1.0 / self.axis_weight) if self.relative_illumination else mi.Float(1.0)
            w = dr.select(valid & active, w, 0.0)
            if self.dispersion:
                # One geometry per ray, so only the hero wavelength goes through the lens; the film
                # averages the ray's wavelengths, hence the factor.
                n = dr.size_v(mi.UnpolarizedSpectrum)
                spectrum = dr.zeros(mi.Spectrum)
                spectrum[0] = w * n
                return ray, spectrum * wav_weight
            return ray, wav_weight * w

        def sample_ray_differential(self, time, wavelength_sample, position_sample, aperture_sample, active=True):
            ray, weight = self.sample_ray(time, wavelength_sample, position_sample, aperture_sample, active)
            return mi.RayDifferential3f(ray), weight

        def to_string(self):
            mode = "exact inverse" if self.exact else f"degree {self.degree} {self.fit or 'taylor'}"
            return (f"PolycSensor[lens={self.lens_path!r}, {mode}, f/{self.f_number:.3g}, "
                    f"sensor {self.sensor_size[0]:g} x {self.sensor_size[1]:g} mm, mm_per_unit={self.mm_per_unit:g}]")

    return PolycSensor


_registered = {}


def register(variant=None):
    """Register the sensor "polyc" with Mitsuba for `variant` (default: the current one; Mitsuba's
    plugins are per variant). Returns the sensor class."""
    if variant is not None:
        mi.set_variant(variant)
    variant = mi.variant()
    if variant is None:
        raise RuntimeError("no Mitsuba variant is set: mi.set_variant('llvm_ad_rgb') (or scalar_rgb, ...) first")
    _check_llvm_variant()
    if variant not in _registered:
        cls = _sensor_class()
        mi.register_sensor("polyc", lambda props: cls(props))
        _registered[variant] = cls
    return _registered[variant]
