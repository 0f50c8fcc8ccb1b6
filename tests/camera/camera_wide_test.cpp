// The camera polynomial for a fisheye: the ray given at its hit on the first surface with a
// stereographic direction (FrontReference::Surface), the domain limited to the image circle with
// the `circle` output, checked against the exact inverse on fisheye-ii (Nikkor 10.5 mm, its image
// circle ~27 mm across inside the 36 × 24 frame): the exact ray's round trip, the fitted
// polynomial's landing error, the no-ray answer, determinism of the fit.
#include "compiler/camera/camera.h"
#include "compiler/camera/camera_fit.h"
#include "compiler/camera/exact_inverse.h"
#include "compiler/camera/jit_camera.h"
#include "compiler/optics/trace.h"
#include "frontend/load.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace polyc;
using namespace polyc::camera;

namespace {

LensSystem lens_named(const std::string& file) {
  return frontend::load_lens(std::string(POLYC_LENS_DIR) + "/" + file).lens;
}

CameraOptions fisheye_options(int degree) {
  CameraOptions o;
  o.degree = degree;
  o.front = FrontReference::Surface;
  o.domain = CameraDomain::ImageCircle;
  return o;
}

std::vector<CameraSample> domain_samples(const CameraGeometry& g, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<CameraSample> s;
  while (int(s.size()) < n) s.push_back(draw_sample(g, rng));
  return s;
}

} // namespace

TEST_CASE("fisheye: the image circle is where the chief ray ends", "[camera][fisheye]") {
  const LensSystem lens = lens_named("fisheye-ii.lens");
  const CameraPolynomial cam = build_camera(lens, fisheye_options(3));
  const CameraGeometry& g = cam.geometry;
  REQUIRE(g.circle_radius > 5.0);
  REQUIRE(g.circle_radius < g.half_diagonal());
  REQUIRE(g.circle_output == int(cam.system.outputs.size()) - 1);
  REQUIRE(g.z_output == g.circle_output - 1);
  CHECK(cam.system.outputs[std::size_t(g.circle_output)].name == "circle");
  CHECK(cam.system.outputs[kOutDx].name == "sx");
  // The chief ray solves just inside the circle and not just outside, in every direction on the
  // sensor (the lens is rotationally symmetric; the radius was found along +x).
  for (double phi : {0.3, 1.7, 2.9, 4.4}) {
    std::vector<CameraSample> s;
    for (double f : {0.99, 1.01})
      s.push_back({f * g.circle_radius * std::cos(phi), f * g.circle_radius * std::sin(phi), 0.0, 0.0, g.lambda_nm});
    std::vector<CameraRay> r(s.size());
    evaluate_exact(cam, s, r);
    CHECK((r[0].status == CameraStatus::Ok || r[0].status == CameraStatus::Vignetted));
    CHECK(r[1].status == CameraStatus::NoSolution);
  }
  // Auto picks the surface front and the circle for the fisheye, and leaves a rectilinear lens
  // as it was: vertex plane, whole frame, the same outputs.
  CameraOptions a;
  a.degree = 3;
  a.front = FrontReference::Auto;
  a.domain = CameraDomain::Auto;
  const CameraPolynomial fish = build_camera(lens, a);
  CHECK(fish.geometry.surface_front());
  CHECK(fish.geometry.circle_radius == g.circle_radius);
  const LensSystem tessar = lens_named("brendel-tessar.lens");
  CameraOptions v;
  v.degree = 3;
  const CameraPolynomial automatic = build_camera(tessar, a), plain = build_camera(tessar, v);
  CHECK_FALSE(automatic.geometry.surface_front());
  CHECK(automatic.geometry.circle_output == -1);
  CHECK(automatic.system.outputs.size() == plain.system.outputs.size());
  // The wide-angle's chief ray is vignetted towards the corners, and at the very corner it has no
  // ray at all: an image circle just inside the half diagonal (where vignetting is not the edge).
  const CameraPolynomial wide = build_camera(lens_named("wideangle.lens"), a);
  CHECK(wide.geometry.surface_front());
  CHECK(wide.geometry.circle_radius > 0.95 * wide.geometry.half_diagonal());
}

TEST_CASE("fisheye: the exact ray at the first surface traces back onto its sensor point", "[camera][fisheye]") {
  const LensSystem lens = lens_named("fisheye-ii.lens");
  const CameraPolynomial cam = build_camera(lens, fisheye_options(3));
  CameraOptions vo = fisheye_options(3);
  vo.front = FrontReference::Vertex;
  const CameraPolynomial vertex = build_camera(lens, vo);
  const CameraGeometry& g = cam.geometry;
  const std::vector<CameraSample> s = domain_samples(g, 120, 5);
  std::vector<CameraRay> at_surface(s.size()), at_vertex(s.size());
  evaluate_exact(cam, s, at_surface);
  evaluate_exact(vertex, s, at_vertex);
  const paths::LightPath image = image_path_to_sensor(lens, 0, 0.0);
  const double R = lens.surfaces[0].radius;
  int ok = 0;
  double steepest = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const CameraRay& r = at_surface[i];
    if (r.status != CameraStatus::Ok) continue;
    ++ok;
    // On the front sphere, and the same line as the vertex-plane ray.
    const double s2 = r.ray.x * r.ray.x + r.ray.y * r.ray.y;
    CHECK(std::abs(r.z - (R - std::sqrt(R * R - s2))) < 1e-9);
    const optics::Ray<double> moved = r.at_vertex_plane();
    CHECK(std::abs(moved.x - at_vertex[i].ray.x) < 1e-8);
    CHECK(std::abs(moved.dy - at_vertex[i].ray.dy) < 1e-12);
    // Stereographic coordinates round-trip.
    double sx, sy, dx, dy, dz;
    to_stereographic(r.ray.dx, r.ray.dy, optics::direction_z(r.ray), sx, sy);
    from_stereographic(sx, sy, dx, dy, dz);
    CHECK(std::abs(dx - r.ray.dx) < 1e-14);
    CHECK(std::abs(dz - optics::direction_z(r.ray)) < 1e-14);
    const LandingError e = landing_error(image, g, s[i], r);
    CHECK(e.sensor_mm < 1e-8);
    CHECK(e.stop_fraction < 1e-8);
    steepest = std::max(steepest, std::acos(-optics::direction_z(r.ray)));
  }
  CHECK(ok > 45);        // half the disk × circle samples are vignetted by a clear semi-aperture
  CHECK(steepest > 1.2); // the samples reach ~70° and more off axis at the front
}

TEST_CASE("fisheye: the fitted surface-front polynomial against the exact inverse", "[camera][fisheye]") {
  const LensSystem lens = lens_named("fisheye-ii.lens");
  CameraPolynomial cam = build_camera(lens, fisheye_options(7));
  CameraFitOptions fo;
  fo.norm = fit::Norm::LeastSquares;
  fit_camera(cam, fo);
  const CameraGeometry& g = cam.geometry;
  const std::vector<CameraSample> s = domain_samples(g, 400, 11);
  std::vector<CameraRay> exact(s.size()), poly(s.size()), jit_rays(s.size());
  evaluate_exact(cam, s, exact);
  evaluate_polynomial(cam, s, poly);
  JitCamera jit(cam, codegen::Precision::f64);
  jit.evaluate(s, jit_rays);
  const paths::LightPath image = image_path_to_sensor(lens, 0, 0.0);
  int n = 0, misses = 0;
  double worst = 0, sum = 0, worst_direction = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (exact[i].status != CameraStatus::Ok) continue;
    ++n;
    CHECK(std::abs(jit_rays[i].ray.dx - poly[i].ray.dx) < 1e-9);
    CHECK(std::abs(jit_rays[i].z - poly[i].z) < 1e-9);
    worst_direction = std::max(worst_direction,
                               std::hypot(poly[i].ray.dx - exact[i].ray.dx, poly[i].ray.dy - exact[i].ray.dy));
    const double e = landing_error(image, g, s[i], poly[i]).sensor_mm;
    if (e >= 1e3) {
      ++misses; // the ray crosses the edge where a thin element's two surfaces meet (docs/camera.md)
      continue;
    }
    worst = std::max(worst, e), sum += e * e;
  }
  const double rms = std::sqrt(sum / std::max(1, n - misses));
  INFO("samples " << n << ", misses " << misses << ", landing max " << 1e3 * worst << " um, rms " << 1e3 * rms
                  << " um, direction " << worst_direction);
  CHECK(n > 170);
  CHECK(misses <= n / 50);
  CHECK(worst < 0.090); // measured 52 um over 1 564 samples (docs/camera.md)
  CHECK(rms < 0.020);
  CHECK(worst_direction < 0.01);
}

TEST_CASE("fisheye: no ray outside the image circle", "[camera][fisheye]") {
  const LensSystem lens = lens_named("fisheye-ii.lens");
  CameraPolynomial cam = build_camera(lens, fisheye_options(5));
  const RayClassification c = classify_rays(cam, 1500, 3);
  INFO("exact rays " << c.exact_rays << ", false " << c.false_rays << ", missed " << c.missed_rays);
  CHECK(c.samples == 1500);
  CHECK(c.exact_rays > 300);
  CHECK(c.exact_rays < 700); // two thirds of the frame has no ray at all
  CHECK(c.false_rays <= c.samples / 100);
  CHECK(c.missed_rays <= c.samples / 60);
  std::vector<CameraSample> corner = {{17.0, 11.0, 0.0, 0.0, cam.geometry.lambda_nm}};
  std::vector<CameraRay> r(1);
  evaluate_polynomial(cam, corner, r);
  CHECK(r[0].status == CameraStatus::OutsideCircle);
  CHECK(to_string(r[0]) == "outside-image-circle");
  CHECK(r[0].weight == 0.0);
}

TEST_CASE("fisheye: refitted aperture outputs at a lower degree answer no-ray as well", "[camera][fisheye]") {
  const LensSystem lens = lens_named("fisheye-ii.lens");
  CameraOptions o = fisheye_options(5);
  o.aperture_degree = 4;
  CameraPolynomial cam = build_camera(lens, o);
  CameraFitOptions fo;
  fo.norm = fit::Norm::LeastSquares;
  fo.apertures = true;
  const CameraFitReport report = fit_camera(cam, fo);
  REQUIRE(report.outputs.size() == cam.system.outputs.size());
  CHECK(report.outputs[kOutFirstAperture].fitted);
  CHECK(cam.system.outputs[kOutFirstAperture].terms.size() < cam.system.outputs[kOutX].terms.size());
  const RayClassification c = classify_rays(cam, 1500, 3);
  INFO("exact rays " << c.exact_rays << ", false " << c.false_rays << ", missed " << c.missed_rays);
  CHECK(c.false_rays <= c.samples / 100);
  CHECK(c.missed_rays <= c.samples / 60);
}

TEST_CASE("fisheye: the camera fit is deterministic for a seed", "[camera][fisheye]") {
  const LensSystem lens = lens_named("fisheye-ii.lens");
  auto fitted = [&](unsigned seed) {
    CameraPolynomial cam = build_camera(lens, fisheye_options(4));
    CameraFitOptions fo;
    fo.norm = fit::Norm::LeastSquares;
    fo.seed = seed;
    fit_camera(cam, fo);
    std::vector<double> c;
    for (const auto& out : cam.system.outputs)
      for (const auto& t : out.terms) c.push_back(t.coefficient);
    return c;
  };
  const std::vector<double> a = fitted(2), b = fitted(2), other = fitted(3);
  CHECK(a == b);
  CHECK(a != other);
}
