// The polynomial camera against the exact tracer: the inversion is exact to the truncation
// degree on real lenses, the exact inverse's ray retraces through the image path onto the sensor
// point and the stop point, it converges on every valid sample of the Angenieux f/1.1, and the
// weight integrates to the exact relative illumination.
#include "compiler/camera/camera.h"
#include "compiler/camera/camera_fit.h"
#include "compiler/camera/exact_inverse.h"
#include "compiler/camera/jit_camera.h"
#include "compiler/optics/trace.h"
#include "compiler/paths/walk.h"
#include "frontend/load.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

using namespace polyc;
using namespace polyc::camera;

namespace {

LensSystem lens_named(const std::string& file) {
  return frontend::load_lens(std::string(POLYC_LENS_DIR) + "/" + file).lens;
}

double max_deviation_from_identity(const poly::TpsSystem& m) {
  const poly::TpsSystem id = poly::TpsSystem::identity(m.variables(), m.degree());
  double worst = 0.0;
  for (std::size_t k = 0; k < m.size(); ++k)
    for (std::size_t i = 0; i < id[k].size(); ++i)
      worst = std::max(worst, std::abs(m[k].coefficients()[i] - id[k].coefficients()[i]));
  return worst;
}

// Samples over the sensor (a fraction of its half size) × the aperture disk.
std::vector<CameraSample> random_samples(const CameraGeometry& g, int n, double field, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<CameraSample> s;
  while (int(s.size()) < n) {
    const double u = unit(rng), v = unit(rng);
    if (u * u + v * v > 1.0) continue;
    s.push_back({field * g.sensor_half_x * unit(rng), field * g.sensor_half_y * unit(rng), u, v, g.lambda_nm});
  }
  return s;
}

// The forward trace of the incoming ray through the image path: sensor point and stop point.
struct Landing {
  optics::TraceResult trace;
  double stop_x = NAN, stop_y = NAN;
};
Landing land(const LensSystem& lens, const CameraRay& r, double lambda_nm) {
  Landing l;
  const paths::LightPath image = paths::image_path(lens, {});
  l.trace = optics::trace(image.path, r.incoming(), lambda_nm);
  for (const auto& rec : l.trace.records)
    if (rec.label == optics::stop_label(1)) l.stop_x = rec.ray.x, l.stop_y = rec.ray.y;
  return l;
}

} // namespace

TEST_CASE("camera: the stop map and its series inverse compose to the identity on real lenses", "[camera]") {
  for (const char* file : {"brendel-tessar.lens", "double-gauss-angenieux.lens", "fisheye.lens"}) {
    CameraOptions o;
    o.degree = 6;
    const CameraPolynomial cam = build_camera(lens_named(file), o);
    INFO(file);
    CHECK(cam.forward.degree() == 7);
    CHECK(max_deviation_from_identity(cam.forward.compose(cam.inverse)) < 1e-9);
    CHECK(max_deviation_from_identity(cam.inverse.compose(cam.forward)) < 1e-9);
    CHECK(cam.system.inputs.size() == 4);
    CHECK(cam.system.outputs[kOutWeight].name == "weight");
  }
}

TEST_CASE("camera: a wavelength band makes lambda an input that passes through the inversion", "[camera]") {
  CameraOptions o;
  o.degree = 4;
  o.lambda_min_nm = 450;
  o.lambda_max_nm = 650;
  const CameraPolynomial cam = build_camera(lens_named("brendel-tessar.lens"), o);
  REQUIRE(cam.system.inputs.size() == 5);
  CHECK(cam.system.inputs[4].name == "lambda");
  CHECK(max_deviation_from_identity(cam.forward.compose(cam.inverse)) < 1e-9);
  // Lateral colour: the polynomial's front ray changes with wavelength, and at each wavelength
  // the exact forward trace of that ray lands near the sensor point.
  const LensSystem lens = lens_named("brendel-tessar.lens");
  const CameraGeometry& g = cam.geometry;
  std::vector<CameraSample> s = {{0.5 * g.sensor_half_x, 0, 0.3, 0.2, 450}, {0.5 * g.sensor_half_x, 0, 0.3, 0.2, 650}};
  std::vector<CameraRay> poly(2);
  evaluate_polynomial(cam, s, poly);
  CHECK(std::abs(poly[1].ray.dx - poly[0].ray.dx) > 1e-5);
  for (std::size_t k = 0; k < 2; ++k) {
    const Landing l = land(lens, poly[k], s[k].lambda_nm);
    INFO("lambda " << s[k].lambda_nm);
    CHECK(std::abs(l.trace.ray.x - s[k].x_sensor) < 0.05);
    CHECK(std::abs(l.stop_x - s[k].u * g.stop_radius) < 0.05);
  }
}

TEST_CASE("camera: the exact inverse's ray retraces onto the sensor point through the stop point", "[camera]") {
  for (const char* file : {"brendel-tessar.lens", "double-gauss.lens", "double-gauss-angenieux.lens", "fisheye.lens"}) {
    const LensSystem lens = lens_named(file);
    CameraOptions o;
    o.degree = 5;
    const CameraPolynomial cam = build_camera(lens, o);
    const std::vector<CameraSample> samples = random_samples(cam.geometry, 200, 0.7, 3);
    std::vector<CameraRay> rays(samples.size());
    evaluate_exact(cam, samples, rays);
    int solved = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (rays[i].status != CameraStatus::Ok) continue;
      ++solved;
      const Landing l = land(lens, rays[i], cam.geometry.lambda_nm);
      INFO(file << " sample " << i);
      REQUIRE(std::isfinite(l.trace.ray.x));
      CHECK(std::abs(l.trace.ray.x - samples[i].x_sensor) < 1e-8);
      CHECK(std::abs(l.trace.ray.y - samples[i].y_sensor) < 1e-8);
      CHECK(std::abs(l.stop_x - samples[i].u * cam.geometry.stop_radius) < 1e-8);
      CHECK(std::abs(l.stop_y - samples[i].v * cam.geometry.stop_radius) < 1e-8);
      CHECK(rays[i].residual_mm <= 1e-10);
      CHECK(rays[i].weight > 0.0);
    }
    int vignetted = 0;
    for (const CameraRay& r : rays) vignetted += r.status == CameraStatus::Vignetted;
    INFO(file << ": " << vignetted << " vignetted");
    // Most of the inner 70 % of the field is unvignetted on these lenses; the fisheye's image
    // circle is smaller than the full-frame sensor, so its outer samples miss the rear element.
    CHECK(solved > (std::string(file) == "fisheye.lens" ? 40 : 100));
  }
}

TEST_CASE("camera: the exact inverse converges on every valid sample of the Angenieux f/1.1", "[camera]") {
  // Valid by construction: sensor-side rays traced exactly to the front without a fatal status
  // and through the stop disk; their (sensor point, stop point) must be solved, from the
  // polynomial's start, to 1e-10 mm.
  const LensSystem lens = lens_named("double-gauss-angenieux.lens");
  CameraOptions o;
  o.degree = 5;
  const CameraPolynomial cam = build_camera(lens, o);
  const CameraGeometry& g = cam.geometry;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<CameraSample> samples;
  while (samples.size() < 1500) {
    paths::PathState<double> st;
    st.ray = {g.sensor_half_x * unit(rng), g.sensor_half_y * unit(rng), 1.6 * g.direction_scale * unit(rng),
              1.6 * g.direction_scale * unit(rng), -1};
    const double xs = st.ray.x, ys = st.ray.y;
    if (!paths::walk(g.path, st, g.lambda_nm, 0.0).ok()) continue;
    const double u = st.stops[0].x / g.stop_radius, v = st.stops[0].y / g.stop_radius;
    if (u * u + v * v >= 1.0) continue;
    samples.push_back({xs, ys, u, v, g.lambda_nm});
  }
  std::vector<CameraRay> rays(samples.size());
  evaluate_exact(cam, samples, rays);
  int failures = 0, vignetted = 0;
  for (const CameraRay& r : rays) {
    failures += r.status == CameraStatus::NoSolution;
    vignetted += r.status == CameraStatus::Vignetted;
  }
  CHECK(failures == 0);
  CHECK(vignetted < int(rays.size()));
}

TEST_CASE("camera: samples without a solution get a status, never a ray", "[camera]") {
  const CameraPolynomial cam = build_camera(lens_named("brendel-tessar.lens"), {});
  const CameraGeometry& g = cam.geometry;
  double start[2] = {0, 0};
  CHECK(exact_inverse(g, {0, 0, 1.2, 0, g.lambda_nm}, start).status == CameraStatus::OutsideAperture);
  CHECK(exact_inverse(g, {NAN, 0, 0, 0, g.lambda_nm}, start).status == CameraStatus::BadInput);
  // Far outside the sensor the stop rim is out of reach of any ray the tracer can follow, or
  // reached only past another semi-aperture.
  const CameraRay far = exact_inverse(g, {400.0, 0, 0.9, 0, g.lambda_nm}, start);
  CHECK(far.status != CameraStatus::Ok);
  CHECK(far.weight == 0.0);
  std::vector<CameraSample> s = {{0, 0, 0.0, 1.01, g.lambda_nm}};
  std::vector<CameraRay> r(1);
  evaluate_polynomial(cam, s, r);
  CHECK(r[0].status == CameraStatus::OutsideAperture);
  CHECK(to_string(r[0]) == "outside-aperture");
}

TEST_CASE("camera: the JIT module agrees with the interpreted polynomial", "[camera]") {
  CameraOptions o;
  o.degree = 5;
  const CameraPolynomial cam = build_camera(lens_named("double-gauss.lens"), o);
  const std::vector<CameraSample> samples = random_samples(cam.geometry, 64, 0.8, 5);
  std::vector<CameraRay> interpreted(samples.size()), jit32(samples.size()), jit64(samples.size());
  evaluate_polynomial(cam, samples, interpreted);
  JitCamera(cam, codegen::Precision::f32).evaluate(samples, jit32);
  JitCamera(cam, codegen::Precision::f64).evaluate(samples, jit64);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    CHECK(jit64[i].ray.x == Approx(interpreted[i].ray.x).margin(1e-9));
    CHECK(jit64[i].ray.dx == Approx(interpreted[i].ray.dx).margin(1e-12));
    CHECK(jit64[i].weight == Approx(interpreted[i].weight).margin(1e-12));
    CHECK(jit32[i].ray.x == Approx(interpreted[i].ray.x).margin(1e-3));
    CHECK(jit32[i].status == interpreted[i].status);
  }
}

namespace {

// E/L at a sensor point, three ways. Exact, forward: the projected solid angle at the sensor of
// the directions whose exact ray gets through every aperture, weighted by T — a midpoint sum over
// a grid of sensor-side directions (dx, dy), no Jacobian involved.
double irradiance_by_directions(const CameraGeometry& g, double xs, double ys, const std::vector<double>& centre,
                                double half, int n) {
  double sum = 0.0;
  const double h = 2.0 * half / n;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      paths::PathState<double> st;
      st.ray = {xs, ys, centre[0] - half + (i + 0.5) * h, centre[1] - half + (j + 0.5) * h, -1};
      const paths::WalkStatus w = paths::walk(g.path, st, g.lambda_nm, 0.0);
      if (w.ok() && w.vignetted.ok()) sum += st.transmittance;
    }
  return sum * h * h;
}

// The camera's estimate: the mean of the weight over the unit aperture disk (a midpoint sum over
// the disk's grid cells).
template <class Evaluate> double irradiance_by_weight(double xs, double ys, double lambda_nm, int n, Evaluate&& eval) {
  std::vector<CameraSample> s;
  const double h = 2.0 / n;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double u = -1 + (i + 0.5) * h, v = -1 + (j + 0.5) * h;
      if (u * u + v * v <= 1.0) s.push_back({xs, ys, u, v, lambda_nm});
    }
  std::vector<CameraRay> r(s.size());
  eval(s, r);
  double sum = 0.0;
  for (const CameraRay& ray : r) sum += ray.weight;
  return sum * h * h / std::numbers::pi;
}

} // namespace

TEST_CASE("camera: the weight integrates to the exact relative illumination", "[camera]") {
  for (const char* file : {"brendel-tessar.lens", "double-gauss.lens"}) {
    const LensSystem lens = lens_named(file);
    CameraOptions o;
    o.degree = 7;
    const CameraPolynomial cam = build_camera(lens, o);
    const CameraGeometry& g = cam.geometry;
    const double diagonal = std::hypot(g.sensor_half_x, g.sensor_half_y);
    std::vector<double> by_directions, by_exact_weight, by_poly_weight;
    for (double f : {0.0, 0.5, 0.9}) {
      const double xs = f * diagonal * 0.8, ys = f * diagonal * 0.6;
      // The direction grid covers the cone through the stop: centred on the chief ray's
      // sensor-side direction, 1.3 times the largest rim offset (both from the polynomial's start).
      std::vector<double> in = {xs, ys, 0, 0}, centre(2);
      poly::evaluate(cam.sensor_direction, in.data(), centre.data());
      double half = 0.0;
      for (int k = 0; k < 16; ++k) {
        const double a = 2 * std::numbers::pi * k / 16;
        std::vector<double> rim = {xs, ys, std::cos(a), std::sin(a)}, d(2);
        poly::evaluate(cam.sensor_direction, rim.data(), d.data());
        half = std::max(half, std::max(std::abs(d[0] - centre[0]), std::abs(d[1] - centre[1])));
      }
      half *= 1.3;
      by_directions.push_back(irradiance_by_directions(g, xs, ys, centre, half, 240));
      by_exact_weight.push_back(
          irradiance_by_weight(xs, ys, g.lambda_nm, 80, [&](const auto& s, auto& r) { evaluate_exact(cam, s, r); }));
      by_poly_weight.push_back(irradiance_by_weight(xs, ys, g.lambda_nm, 240,
                                                    [&](const auto& s, auto& r) { evaluate_polynomial(cam, s, r); }));
    }
    for (std::size_t k = 0; k < by_directions.size(); ++k) {
      INFO(file << " field point " << k << ": directions " << by_directions[k] << ", exact weight "
                << by_exact_weight[k] << ", polynomial weight " << by_poly_weight[k]);
      CHECK(by_exact_weight[k] == Approx(by_directions[k]).epsilon(0.01));
      CHECK(by_poly_weight[k] == Approx(by_directions[k]).epsilon(0.02));
      // relative illumination against the axis
      CHECK(by_poly_weight[k] / by_poly_weight[0] == Approx(by_directions[k] / by_directions[0]).epsilon(0.02));
    }
    INFO(file);
    CHECK(by_directions[2] < by_directions[0]); // cos⁴ and vignetting do fall off
  }
}

TEST_CASE("camera: the minimax-fitted degree-7 camera lands within 4 um over the whole sensor", "[camera][fit]") {
  // Taylor about the axis misses the goal at the field corners (double Gauss ~10 um at degree 7);
  // the fit over sensor x aperture meets it on samples it was not trained on.
  const LensSystem lens = lens_named("double-gauss.lens");
  CameraOptions o;
  o.degree = 7;
  CameraPolynomial taylor = build_camera(lens, o);
  CameraPolynomial fitted = taylor;
  fit_camera(fitted, {});
  CHECK(fitted.system.accuracy.method == "minimax");
  measure_accuracy(taylor, lens, 400, 9);
  const double stop_error = measure_accuracy(fitted, lens, 400, 9);
  INFO("Taylor max " << taylor.system.accuracy.max_error << " mm, fitted " << fitted.system.accuracy.max_error);
  REQUIRE(fitted.system.accuracy.rays > 300);
  CHECK(fitted.system.accuracy.max_error < 0.004);
  CHECK(stop_error < 0.005);
  CHECK(fitted.system.accuracy.max_error < taylor.system.accuracy.max_error);
}

TEST_CASE("camera: focus as an input agrees with a camera built at that sensor shift", "[camera][focus]") {
  const LensSystem lens = lens_named("double-gauss.lens");
  CameraOptions varying;
  varying.degree = 6;
  varying.focus_range_mm = 2.0;
  const CameraPolynomial cam = build_camera(lens, varying);
  REQUIRE(cam.system.inputs.size() == 5);
  CHECK(cam.system.inputs[4].name == "focus");
  CameraOptions fixed = varying;
  fixed.focus_range_mm = 0.0;
  fixed.focus_mm = 1.5;
  const CameraPolynomial at = build_camera(lens, fixed);
  const std::vector<CameraSample> base = random_samples(cam.geometry, 60, 0.5, 13);
  std::vector<CameraSample> s = base;
  for (CameraSample& x : s) x.focus_mm = 1.5;
  std::vector<CameraRay> var_exact(s.size()), fixed_exact(s.size()), var_poly(s.size());
  evaluate_exact(cam, s, var_exact);
  evaluate_exact(at, s, fixed_exact);
  evaluate_polynomial(cam, s, var_poly);
  const paths::LightPath image = image_path_to_sensor(lens, 0, 1.5);
  std::vector<CameraSample> unshifted = s;
  for (CameraSample& x : unshifted) x.focus_mm = 0.0;
  std::vector<CameraRay> ignoring(s.size());
  evaluate_polynomial(cam, unshifted, ignoring);
  int ok = 0;
  double worst = 0.0, worst_ignoring = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (fixed_exact[i].status != CameraStatus::Ok) continue;
    ++ok;
    REQUIRE(var_exact[i].status == CameraStatus::Ok);
    CHECK(var_exact[i].ray.x == Approx(fixed_exact[i].ray.x).margin(1e-9));
    CHECK(var_exact[i].ray.dx == Approx(fixed_exact[i].ray.dx).margin(1e-11));
    CHECK(var_exact[i].weight == Approx(fixed_exact[i].weight).epsilon(1e-9));
    // the varying polynomial's ray lands on the shifted sensor (degree 6 in five variables:
    // a few tens of µm at half the field), far closer than the rays for the unshifted sensor
    const optics::TraceResult t = optics::trace(image.path, var_poly[i].incoming(), cam.geometry.lambda_nm);
    const optics::TraceResult t0 = optics::trace(image.path, ignoring[i].incoming(), cam.geometry.lambda_nm);
    worst = std::max(worst, std::hypot(t.ray.x - s[i].x_sensor, t.ray.y - s[i].y_sensor));
    worst_ignoring = std::max(worst_ignoring, std::hypot(t0.ray.x - s[i].x_sensor, t0.ray.y - s[i].y_sensor));
  }
  CHECK(ok > 40);
  INFO("landing on the shifted sensor: " << worst << " mm, ignoring the shift " << worst_ignoring << " mm");
  CHECK(worst < 0.05);
  CHECK(worst < 0.2 * worst_ignoring);
  // The shift moves the rays: at 1.5 mm the axial sample's rim ray leaves at another height.
  std::vector<CameraSample> rim = {{0, 0, 1.0, 0, cam.geometry.lambda_nm, 0.0},
                                   {0, 0, 1.0, 0, cam.geometry.lambda_nm, 1.5}};
  std::vector<CameraRay> r(2);
  evaluate_exact(cam, rim, r);
  CHECK(std::abs(r[1].ray.dx - r[0].ray.dx) > 1e-4);
}
