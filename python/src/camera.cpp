// polyc.camera and polyc.Camera: the polynomial camera of compiler/camera (build_camera, refitted
// by fit_camera on request) JIT-compiled through JitCamera, or its exact inverse (Newton on the
// exact tracer); samples (sensor point, aperture point) in, the ray into the lens and its weight
// out, as `polyc camera` writes them, evaluated with the GIL released.
#include "arrays.h"
#include "lens.h"
#include "system.h"

#include "compiler/camera/camera.h"
#include "compiler/camera/camera_fit.h"
#include "compiler/camera/exact_inverse.h"
#include "compiler/camera/jit_camera.h"
#include "compiler/driver/driver.h"

#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

namespace polyc::python {

namespace nb = nanobind;
using namespace nb::literals;

namespace {

struct Camera {
  std::shared_ptr<const LensFile> file;
  camera::CameraPolynomial poly;          // the polynomial (the exact inverse's start when exact)
  std::unique_ptr<camera::JitCamera> jit; // its machine code; null for the exact inverse
  bool exact = false;
  codegen::Precision precision = codegen::Precision::f32;
  // accuracy(): measured on first request (the exact inverse on `rays` samples), then kept.
  std::mutex measuring;
  std::optional<double> stop_error;
  int measured_rays = 0;

  const camera::CameraGeometry& geometry() const { return poly.geometry; }
};

// The camera's status of a sample, with the 1-based surface concerned and, for no-solution, the
// ray status that stopped the last tried ray (polyc.trace's codes).
struct StatusColumns {
  std::vector<std::int32_t> status, surface, reason;
  explicit StatusColumns(std::size_t n) : status(n), surface(n), reason(n) {}
  void set(std::size_t i, const camera::CameraRay& r) {
    status[i] = std::int32_t(r.status);
    const bool named = r.status == camera::CameraStatus::Vignetted || r.status == camera::CameraStatus::NoSolution;
    surface[i] = named && !r.blocked.ok() && r.blocked.surface >= 0 ? r.blocked.surface + 1 : 0;
    reason[i] = r.status == camera::CameraStatus::NoSolution ? std::int32_t(r.blocked.status) : 0;
  }
};

Camera* make_camera(const Lens& lens, int degree, std::optional<std::string> fit, const std::string& precision,
                    double focus_shift, std::optional<double> focus_range, double lambda_nm,
                    std::optional<std::pair<double, double>> band, std::optional<std::string> zoom, bool exact,
                    int fit_samples, const std::string& front, const std::string& domain, int aperture_degree,
                    bool fit_apertures, std::size_t fit_flops, int fit_degree) {
  if (precision != "float" && precision != "double")
    throw nb::value_error(("precision '" + precision + "': expected 'float' or 'double'").c_str());
  if (exact && precision != "double")
    throw nb::value_error("the exact inverse computes in double: leave precision at None or give 'double'");
  if (fit && *fit != "minimax" && *fit != "lsq")
    throw nb::value_error(("fit '" + *fit + "': expected None, 'minimax' or 'lsq'").c_str());
  if (fit && exact)
    throw nb::value_error("fit refits the polynomial; the exact inverse (exact=True) does not use it: give one");
  if (!std::isfinite(focus_shift)) throw nb::value_error("focus_shift must be a finite number of mm");
  if (focus_range && !(*focus_range > 0.0 && std::isfinite(*focus_range)))
    throw nb::value_error("focus_range must be a positive number of mm (or None: a fixed sensor)");
  if (fit_samples < 0) throw nb::value_error("fit_samples must be >= 0 (0: 4 per coefficient + 200)");
  if (aperture_degree < 0) throw nb::value_error("aperture_degree must be >= 0 (0: the camera's degree)");
  if (fit_apertures && !fit) throw nb::value_error("fit_apertures refits the aperture outputs: give fit too");
  if (fit_flops > 0 && !fit)
    throw nb::value_error("fit_flops is a sparse fit of the polynomial: give fit='lsq' or fit='minimax' too");
  if (fit_degree < 1 || fit_degree > poly::kMaxDegree)
    throw nb::value_error(
        ("fit_degree " + std::to_string(fit_degree) + " is outside 1.." + std::to_string(poly::kMaxDegree)).c_str());
  camera::CameraOptions o;
  o.degree = degree;
  o.lambda_nm = lambda_nm;
  if (band) {
    if (!(band->first > 0.0 && band->second > band->first))
      throw nb::value_error("band=(MIN, MAX): wavelengths in nm with 0 < MIN < MAX");
    o.lambda_min_nm = band->first;
    o.lambda_max_nm = band->second;
  }
  o.focus_mm = focus_shift;
  o.focus_range_mm = focus_range.value_or(0.0);
  o.aperture_degree = aperture_degree;
  try {
    o.front = camera::parse_front(front);
    o.domain = camera::parse_domain(domain);
    o.zoom = zoom ? driver::zoom_position(lens.lens(), *zoom) : 0;
  } catch (const std::invalid_argument& e) {
    throw nb::value_error(e.what());
  }
  auto cam = std::make_unique<Camera>();
  cam->file = lens.file;
  cam->exact = exact;
  cam->precision = precision == "double" ? codegen::Precision::f64 : codegen::Precision::f32;
  nb::gil_scoped_release release;
  try {
    cam->poly = camera::build_camera(lens.lens(), o);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(lens.origin + ": " + e.what()); // ValueError
  }
  if (fit) {
    camera::CameraFitOptions fo;
    fo.norm = *fit == "lsq" ? fit::Norm::LeastSquares : fit::Norm::Minimax;
    fo.samples = fit_samples;
    fo.apertures = fit_apertures;
    fo.flop_budget = fit_flops;
    fo.sparse_degree = fit_degree;
    camera::fit_camera(cam->poly, fo); // fit::FitError (too few solved samples): RuntimeError
  }
  if (!exact) cam->jit = std::make_unique<camera::JitCamera>(cam->poly, cam->precision);
  return cam.release();
}

unsigned worker_count(int threads, std::size_t n, std::size_t per_worker) {
  unsigned w = threads > 0 ? unsigned(threads) : std::max(1u, std::thread::hardware_concurrency());
  return unsigned(std::clamp<std::size_t>(n / per_worker, 1, w));
}

// The polynomial: the inputs read in place by the kernel, the statuses as ray_from_outputs sets them.
template <class T> nb::dict sample_polynomial(const Camera& c, const std::vector<AnyArray>& inputs, int threads) {
  const camera::JitCamera& jit = *c.jit;
  const polyc_path& path = jit.path();
  const std::size_t n = inputs.front().shape(0);
  std::vector<const T*> in;
  for (std::size_t i = 0; i < inputs.size(); ++i) in.push_back(data_as<T>(inputs[i], path.inputs[i].name));
  std::vector<std::vector<T>> out(path.num_outputs, std::vector<T>(n));
  std::vector<T*> op;
  for (auto& col : out) op.push_back(col.data());
  StatusColumns s(n);
  {
    nb::gil_scoped_release release;
    jit.module().eval_parallel(path, reinterpret_cast<const void* const*>(in.data()),
                               reinterpret_cast<void* const*>(op.data()), n, unsigned(std::max(threads, 0)));
    // Each row through ray_from_outputs: statuses (aperture, vignetting, image circle) and, for a
    // surface front, the hit and stereographic direction turned into the vertex-plane ray.
    std::vector<double> row(out.size());
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = 0; k < out.size(); ++k) row[k] = double(out[k][i]);
      camera::CameraSample sample;
      sample.x_sensor = double(in[0][i]), sample.y_sensor = double(in[1][i]);
      sample.u = double(in[2][i]), sample.v = double(in[3][i]);
      const camera::CameraRay r = camera::ray_from_outputs(c.poly, sample, row.data());
      const optics::Ray<double> incoming = r.incoming(); // towards the scene → into the lens
      out[camera::kOutX][i] = T(incoming.x), out[camera::kOutY][i] = T(incoming.y);
      out[camera::kOutDx][i] = T(incoming.dx), out[camera::kOutDy][i] = T(incoming.dy);
      out[camera::kOutWeight][i] = T(r.weight);
      s.set(i, r);
    }
  }
  nb::dict d;
  d["x"] = to_numpy(std::move(out[camera::kOutX]));
  d["y"] = to_numpy(std::move(out[camera::kOutY]));
  d["dx"] = to_numpy(std::move(out[camera::kOutDx]));
  d["dy"] = to_numpy(std::move(out[camera::kOutDy]));
  d["T"] = to_numpy(std::move(out[camera::kOutT]));
  d["weight"] = to_numpy(std::move(out[camera::kOutWeight]));
  d["status"] = to_numpy(std::move(s.status));
  d["status_surface"] = to_numpy(std::move(s.surface));
  d["status_reason"] = to_numpy(std::move(s.reason));
  return d;
}

// The exact inverse, sample by sample (1–8 k per second and core), split over threads.
nb::dict sample_exact(const Camera& c, const std::vector<AnyArray>& inputs, int threads) {
  const camera::CameraGeometry& g = c.geometry();
  const std::size_t n = inputs.front().shape(0);
  const char* names[] = {"x_sensor", "y_sensor", "u", "v"};
  std::vector<const double*> in;
  for (std::size_t i = 0; i < 4; ++i) in.push_back(data_as<double>(inputs[i], names[i]));
  std::size_t next = 4;
  const double* lambda = g.lambda_input >= 0 ? data_as<double>(inputs[next++], "lambda_nm") : nullptr;
  const double* focus = g.focus_input >= 0 ? data_as<double>(inputs[next++], "focus_shift") : nullptr;
  std::vector<camera::CameraSample> samples(n);
  std::vector<camera::CameraRay> rays(n);
  StatusColumns s(n);
  std::vector<double> x(n), y(n), dx(n), dy(n), t(n), weight(n);
  {
    nb::gil_scoped_release release;
    for (std::size_t i = 0; i < n; ++i)
      samples[i] = {
          in[0][i], in[1][i], in[2][i], in[3][i], lambda ? lambda[i] : g.lambda_nm, focus ? focus[i] : g.focus_mm};
    const unsigned workers = worker_count(threads, n, 64);
    std::vector<std::thread> pool;
    for (unsigned w = 0; w < workers; ++w)
      pool.emplace_back([&, w] {
        const std::size_t b = n * w / workers, e = n * (w + 1) / workers;
        camera::evaluate_exact(c.poly, std::span(samples).subspan(b, e - b), std::span(rays).subspan(b, e - b));
      });
    for (auto& th : pool) th.join();
    for (std::size_t i = 0; i < n; ++i) {
      const optics::Ray<double> r = rays[i].incoming();
      x[i] = r.x, y[i] = r.y, dx[i] = r.dx, dy[i] = r.dy;
      t[i] = rays[i].transmittance;
      weight[i] = rays[i].weight;
      s.set(i, rays[i]);
    }
  }
  nb::dict d;
  d["x"] = to_numpy(std::move(x));
  d["y"] = to_numpy(std::move(y));
  d["dx"] = to_numpy(std::move(dx));
  d["dy"] = to_numpy(std::move(dy));
  d["T"] = to_numpy(std::move(t));
  d["weight"] = to_numpy(std::move(weight));
  d["status"] = to_numpy(std::move(s.status));
  d["status_surface"] = to_numpy(std::move(s.surface));
  d["status_reason"] = to_numpy(std::move(s.reason));
  return d;
}

nb::dict sample(const Camera& c, const std::vector<AnyArray>& inputs, int threads) {
  const std::size_t expected = c.poly.system.inputs.size();
  if (inputs.size() != expected)
    throw nb::value_error(
        ("the camera takes " + std::to_string(expected) + " inputs, " + std::to_string(inputs.size()) + " given")
            .c_str());
  const std::size_t n = inputs.front().shape(0);
  for (std::size_t i = 0; i < inputs.size(); ++i) check_length(inputs[i], n, c.poly.system.inputs[i].name);
  if (c.exact) return sample_exact(c, inputs, threads);
  return c.precision == codegen::Precision::f64 ? sample_polynomial<double>(c, inputs, threads)
                                                : sample_polynomial<float>(c, inputs, threads);
}

// The polynomial's landing error on the sensor against the exact inverse (measure_accuracy), once.
nb::dict accuracy(Camera& c, int rays) {
  nb::dict d;
  if (c.exact) {
    d["method"] = "exact";
    d["max_error"] = nb::none();
    d["rms_error"] = nb::none();
    d["stop_error"] = nb::none();
    d["rays"] = 0;
    d["measured"] = false;
    return d;
  }
  if (rays < 1) throw nb::value_error("rays must be >= 1");
  {
    nb::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(c.measuring);
    if (!c.stop_error || c.measured_rays != rays) {
      c.stop_error = camera::measure_accuracy(c.poly, c.file->lens, rays);
      c.measured_rays = rays;
    }
  }
  const poly::Accuracy& a = c.poly.system.accuracy;
  d["method"] = a.method;
  d["max_error"] = a.measured() ? nb::cast(a.max_error) : nb::none();
  d["rms_error"] = a.measured() ? nb::cast(a.rms_error) : nb::none();
  d["stop_error"] = a.measured() ? nb::cast(*c.stop_error) : nb::none();
  d["rays"] = a.rays;
  d["measured"] = a.measured(); // false when no sample had an exact solution
  return d;
}

// The camera polynomial in arrays (system.h) with what an evaluator elsewhere needs to turn its
// outputs into rays: x, y, dx, dy are the ray at the first vertex plane travelling towards the
// scene (sample() negates dx, dy: into the lens); a sample is vignetted when an aperture output
// exceeds 1 and outside the aperture when u^2 + v^2 > 1. For the exact inverse it is its start.
nb::dict camera_system(const Camera& c) {
  const camera::CameraGeometry& g = c.geometry();
  nb::dict d = system_arrays(c.poly.system);
  d["direction"] = "towards the scene";
  d["stop_radius"] = g.stop_radius;
  d["stop_surface"] = g.stop_surface + 1;
  nb::dict sensor;
  sensor["width"] = 2 * g.sensor_half_x;
  sensor["height"] = 2 * g.sensor_half_y;
  d["sensor"] = sensor;
  std::vector<std::string> apertures;
  for (std::size_t k = 0; k < g.aperture_surfaces.size(); ++k)
    apertures.push_back(c.poly.system.outputs[camera::kOutFirstAperture + k].name);
  d["aperture_outputs"] = apertures;
  // Surface front: x, y, z at the hit on the first surface, sx, sy stereographic; the circle
  // output (> 1: no ray) when the camera has an image circle.
  d["front"] = g.surface_front() ? "surface" : "vertex";
  d["image_circle_radius"] = g.circle_radius > 0.0 ? nb::cast(g.circle_radius) : nb::none();
  d["image_circle_slope"] = g.circle_slope;
  d["lambda_nm"] = g.lambda_nm;
  d["focus_shift"] = g.focus_mm;
  return d;
}

std::string status_text(int status, int surface, int reason) {
  if (status < 0 || status > int(camera::CameraStatus::OutsideCircle))
    throw nb::value_error(("unknown camera status code " + std::to_string(status)).c_str());
  if (reason < 0 || reason > int(optics::RayStatus::Backwards))
    throw nb::value_error(("unknown ray status code " + std::to_string(reason)).c_str());
  camera::CameraRay r;
  r.status = camera::CameraStatus(status);
  if (r.status == camera::CameraStatus::Vignetted) r.blocked = {optics::RayStatus::Vignetted, surface - 1, -1};
  if (r.status == camera::CameraStatus::NoSolution) r.blocked = {optics::RayStatus(reason), surface - 1, -1};
  return camera::to_string(r);
}

} // namespace

void bind_camera(nb::module_& m) {
  nb::class_<Camera>(m, "Camera",
                     "A lens's camera: sensor point and aperture point to the ray into the lens (polyc.camera).")
      .def_prop_ro("exact", [](const Camera& c) { return c.exact; })
      .def_prop_ro("degree", [](const Camera& c) { return c.poly.system.degree; })
      .def_prop_ro("method",
                   [](const Camera& c) { return c.exact ? std::string("exact") : c.poly.system.accuracy.method; })
      .def_prop_ro("precision",
                   [](const Camera& c) { return c.precision == codegen::Precision::f64 ? "double" : "float"; })
      .def_prop_ro("dtype",
                   [](const Camera& c) { return c.precision == codegen::Precision::f64 ? "float64" : "float32"; })
      .def_prop_ro(
          "inputs",
          [](const Camera& c) {
    std::vector<std::string> names;
    for (const poly::Variable& v : c.poly.system.inputs) names.push_back(v.name);
    return names;
          })
      .def_prop_ro("lambda_nm", [](const Camera& c) { return c.geometry().lambda_nm; })
      .def_prop_ro("band",
                   [](const Camera& c) -> std::optional<std::pair<double, double>> {
                     const auto& g = c.geometry();
                     if (g.lambda_input < 0) return std::nullopt;
                     return std::pair(g.lambda_nm - g.lambda_half_band, g.lambda_nm + g.lambda_half_band);
                   })
      .def_prop_ro("focus_shift", [](const Camera& c) { return c.geometry().focus_mm; })
      .def_prop_ro("focus_range",
                   [](const Camera& c) -> std::optional<double> {
                     if (c.geometry().focus_input < 0) return std::nullopt;
                     return c.geometry().focus_half_range;
                   })
      .def_prop_ro("stop_radius", [](const Camera& c) { return c.geometry().stop_radius; })
      .def_prop_ro(
          "sensor",
          [](const Camera& c) {
    nb::dict d;
    d["width"] = 2 * c.geometry().sensor_half_x;
    d["height"] = 2 * c.geometry().sensor_half_y;
    return d;
          })
      .def_prop_ro(
          "aperture_surfaces",
          [](const Camera& c) {
    std::vector<int> s;
    for (int k : c.geometry().aperture_surfaces) s.push_back(k + 1);
    return s;
          })
      .def("_sample", &sample, "inputs"_a, "threads"_a)
      .def("system", &camera_system,
           "The camera polynomial in arrays (inputs with offset/scale, outputs, exponents, coefficients) with "
           "stop_radius, sensor, aperture_outputs, lambda_nm, focus_shift and the direction convention.")
      .def("accuracy", &accuracy, "rays"_a = 2000,
           "The polynomial's error against the exact inverse on `rays` uniform samples of the sensor x aperture "
           "disk: method, max_error, rms_error (mm on the sensor), stop_error (fraction of the stop radius), rays.")
      .def("__repr__", [](const Camera& c) {
        return std::string("<polyc.Camera ") +
               (c.exact ? "exact inverse"
                        : "degree " + std::to_string(c.poly.system.degree) + " " + c.poly.system.accuracy.method +
                              ", " + (c.precision == codegen::Precision::f64 ? "double" : "float")) +
               ">";
      });
  m.def("_camera", &make_camera, "lens"_a, "degree"_a, "fit"_a.none(), "precision"_a, "focus_shift"_a,
        "focus_range"_a.none(), "lambda_nm"_a, "band"_a.none(), "zoom"_a.none(), "exact"_a, "fit_samples"_a, "front"_a,
        "domain"_a, "aperture_degree"_a, "fit_apertures"_a, "fit_flops"_a, "fit_degree"_a,
        nb::rv_policy::take_ownership);
  m.def("_camera_status_text", &status_text, "status"_a, "surface"_a, "reason"_a);
}

} // namespace polyc::python
