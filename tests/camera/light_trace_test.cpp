// Light tracing (scene point + aperture point → sensor point, weight) against the exact tracer:
// the series inversion is exact to its degree, the polynomial's ray traced forward exactly lands
// on the polynomial's sensor point through the stop point, the Newton solve to 1e-8 mm, and the
// weight integrates to the flux a point source sends through the pupil (a direction grid, no
// Jacobian involved).
#include "compiler/camera/light_trace.h"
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

std::vector<LightSample> random_samples(const LightTraceGeometry& g, int n, double field, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<LightSample> s;
  while (int(s.size()) < n) {
    const double u = unit(rng), v = unit(rng);
    if (u * u + v * v > 1.0) continue;
    s.push_back({field * g.field_half_mm * unit(rng), field * g.field_half_mm * unit(rng), u, v, g.lambda_nm});
  }
  return s;
}

// The exact forward trace of the produced ray from the scene point: sensor point and stop point.
struct Landing {
  optics::TraceResult trace;
  double stop_x = NAN, stop_y = NAN;
};
Landing land(const LightTraceGeometry& g, const LightSample& s, const LightRay& r) {
  Landing l;
  l.trace = optics::trace(g.path.path, r.incoming(s), s.lambda_nm);
  for (const auto& rec : l.trace.records)
    if (rec.label == optics::stop_label(1)) l.stop_x = rec.ray.x, l.stop_y = rec.ray.y;
  return l;
}

} // namespace

TEST_CASE("light trace: the object-side stop map and its series inverse compose to the identity", "[camera][light]") {
  for (const char* file : {"brendel-tessar.lens", "double-gauss.lens"}) {
    LightTraceOptions o;
    o.degree = 6;
    o.object_distance_mm = 1500;
    const LightTracePolynomial lt = build_light_trace(lens_named(file), o);
    INFO(file);
    // The scene field (a few hundred mm) makes F's coefficients larger than the camera's: the
    // rounding of the composition reaches a few 1e-8.
    CHECK(max_deviation_from_identity(lt.forward.compose(lt.inverse)) < 1e-7);
    CHECK(max_deviation_from_identity(lt.inverse.compose(lt.forward)) < 1e-7);
    CHECK(lt.system.outputs[kLightWeight].name == "weight");
  }
}

TEST_CASE("light trace: the exact solve and the polynomial land where the exact tracer does", "[camera][light]") {
  // Tolerances (docs/camera.md): exact within 1e-8 mm on the sensor and at the stop; the Taylor
  // degree-7 polynomial's ray, traced exactly, within 60 um (tessar) / 20 um (double Gauss) of
  // its own sensor point and 0.5 % of the stop radius of (u, v), over the scene plane at 1.5 m
  // that the whole frame sees (x, y up to 0.7 of the half diagonal's field: the frame corners).
  struct Case {
    const char* file;
    double sensor_um, stop_fraction;
  };
  for (const Case c : {Case{"brendel-tessar.lens", 60.0, 0.005}, Case{"double-gauss.lens", 20.0, 0.005}}) {
    LightTraceOptions o;
    o.degree = 7;
    o.object_distance_mm = 1500;
    const LightTracePolynomial lt = build_light_trace(lens_named(c.file), o);
    const LightTraceGeometry& g = lt.geometry;
    const auto samples = random_samples(g, 300, 0.7, 3);
    std::vector<LightRay> poly(samples.size()), exact(samples.size());
    evaluate_light_polynomial(lt, samples, poly);
    evaluate_light_exact(lt, samples, exact);
    double worst_exact = 0, worst_exact_stop = 0, worst_poly = 0, worst_poly_stop = 0, worst_weight = 0;
    int compared = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const LightSample& s = samples[i];
      if (exact[i].status != CameraStatus::Ok || poly[i].status != CameraStatus::Ok) continue;
      ++compared;
      const Landing le = land(g, s, exact[i]);
      REQUIRE(le.trace.status.ok());
      worst_exact = std::max(worst_exact,
                             std::hypot(le.trace.ray.x - exact[i].x_sensor, le.trace.ray.y - exact[i].y_sensor));
      worst_exact_stop = std::max(worst_exact_stop,
                                  std::hypot(le.stop_x - s.u * g.stop_radius, le.stop_y - s.v * g.stop_radius));
      const Landing lp = land(g, s, poly[i]);
      REQUIRE(lp.trace.status.ok());
      worst_poly = std::max(worst_poly,
                            std::hypot(lp.trace.ray.x - poly[i].x_sensor, lp.trace.ray.y - poly[i].y_sensor));
      worst_poly_stop = std::max(worst_poly_stop,
                                 std::hypot(lp.stop_x - s.u * g.stop_radius, lp.stop_y - s.v * g.stop_radius));
      worst_weight = std::max(worst_weight, std::abs(poly[i].weight / exact[i].weight - 1.0));
    }
    INFO(c.file << ": " << compared << " samples; exact " << worst_exact << " / " << worst_exact_stop
                << " mm, polynomial " << 1e3 * worst_poly << " um, stop " << worst_poly_stop / g.stop_radius
                << " of r, weight " << worst_weight);
    CHECK(compared > 200);
    CHECK(worst_exact < 1e-8);
    CHECK(worst_exact_stop < 1e-8);
    CHECK(worst_poly < c.sensor_um * 1e-3);
    CHECK(worst_poly_stop < c.stop_fraction * g.stop_radius);
    CHECK(worst_weight < 0.02);
  }
}

TEST_CASE("light trace: the weight integrates to the flux a point source sends through the pupil", "[camera][light]") {
  // mean(weight) over the (u, v) disk = ∫ T dω over the directions whose exact ray passes the stop
  // unvignetted: the second summed on a grid of directions at the scene point, traced exactly.
  for (const char* file : {"brendel-tessar.lens", "double-gauss.lens"}) {
    const LensSystem lens = lens_named(file);
    LightTraceOptions o;
    o.degree = 7;
    o.object_distance_mm = 1500;
    const LightTracePolynomial lt = build_light_trace(lens, o);
    const LightTraceGeometry& g = lt.geometry;
    for (double f : {0.0, 0.6}) {
      const double xo = f * g.field_half_mm * 0.8, yo = f * g.field_half_mm * 0.6;
      // (u, v) stratified in r² and angle: equal-area cells of the disk, one sample at each centre.
      const int nr = 64, nt = 128; // vignetting edges cross the disk: 24 x 48 is 1.4 % off, 48 x 96 0.8 %
      std::vector<LightSample> s;
      for (int i = 0; i < nr; ++i)
        for (int j = 0; j < nt; ++j) {
          const double r = std::sqrt((i + 0.5) / nr), t = 2 * std::numbers::pi * (j + 0.5) / nt;
          s.push_back({xo, yo, r * std::cos(t), r * std::sin(t), g.lambda_nm});
        }
      std::vector<LightRay> poly(s.size()), exact(s.size());
      evaluate_light_polynomial(lt, s, poly);
      evaluate_light_exact(lt, s, exact);
      double mean_poly = 0, mean_exact = 0, half = 0, cx = 0, cy = 0;
      for (std::size_t i = 0; i < s.size(); ++i) mean_poly += poly[i].weight / s.size();
      for (std::size_t i = 0; i < s.size(); ++i) mean_exact += exact[i].weight / s.size();
      // The direction grid: centred on the chief ray, 1.3 times the largest rim offset.
      for (std::size_t i = 0; i < s.size(); ++i) cx += exact[i].dx / s.size(), cy += exact[i].dy / s.size();
      for (std::size_t i = 0; i < s.size(); ++i)
        if (std::isfinite(exact[i].dx))
          half = std::max(half, std::max(std::abs(exact[i].dx - cx), std::abs(exact[i].dy - cy)));
      half *= 1.3;
      const int n = 400;
      const double h = 2 * half / n;
      double flux = 0.0;
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          paths::PathState<double> st;
          st.ray = {xo, yo, cx - half + (a + 0.5) * h, cy - half + (b + 0.5) * h, +1};
          const paths::WalkStatus w = paths::walk(g.path, st, g.lambda_nm, 0.0);
          if (!w.ok() || !w.vignetted.ok()) continue; // the stop vignettes too: it is the pupil here
          const double d0 = cx - half + (a + 0.5) * h, d1 = cy - half + (b + 0.5) * h;
          flux += st.transmittance * h * h / std::sqrt(1.0 - d0 * d0 - d1 * d1);
        }
      INFO(file << " field " << f << ": grid " << flux << " sr, exact weight " << mean_exact << ", polynomial "
                << mean_poly);
      CHECK(flux > 0.0);
      CHECK(std::abs(mean_exact / flux - 1.0) < 0.01);
      CHECK(std::abs(mean_poly / flux - 1.0) < 0.02);
    }
  }
}

TEST_CASE("light trace: bad options and samples get a clear error or status", "[camera][light]") {
  const LensSystem lens = lens_named("brendel-tessar.lens");
  LightTraceOptions o;
  o.object_distance_mm = -5;
  CHECK_THROWS_WITH(build_light_trace(lens, o), Catch::Contains("positive number of mm"));
  o.object_distance_mm = 1500;
  o.degree = 3;
  const LightTracePolynomial lt = build_light_trace(lens, o);
  std::vector<LightSample> s = {{0, 0, 0.9, 0.9, 587.56}, {NAN, 0, 0, 0, 587.56}};
  std::vector<LightRay> r(2), e(2);
  evaluate_light_polynomial(lt, s, r);
  evaluate_light_exact(lt, s, e);
  CHECK(r[0].status == CameraStatus::OutsideAperture);
  CHECK(e[0].status == CameraStatus::OutsideAperture);
  CHECK(r[1].status == CameraStatus::BadInput);
  CHECK(e[1].status == CameraStatus::BadInput);
  CHECK(r[0].weight == 0.0);
  CHECK(to_string(e[0]) == "outside-aperture");
}
