// Caustic splatting against the exact tracer: the splat conserves the beam's flux × T, the
// polynomial's Jacobian footprint matches central differences of the exact trace, and the beam
// waist of the thick biconvex lens at degree 3 sits where the exact trace puts it, in front of
// the paraxial focus (degree 1).
#include "compiler/camera/caustic.h"
#include "frontend/load.h"
#include "frontend/paraxial.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace polyc;
using namespace polyc::camera;

namespace {
LensSystem lens_named(const std::string& file) {
  return frontend::load_lens(std::string(POLYC_LENS_DIR) + "/" + file).lens;
}
} // namespace

TEST_CASE("caustic: the splat deposits the beam's flux times the exact transmittance", "[camera][caustic]") {
  const LensSystem lens = lens_named("edmund-nt49-291.lens");
  BeamOptions o;
  o.degree = 3;
  o.plane_mm = -4.0; // in front of the focus: the spot is a few mm wide
  const Beam beam = build_beam(lens, o);
  SplatOptions so;
  so.rays_across = 128;
  for (BeamEvaluator e : {BeamEvaluator::Polynomial, BeamEvaluator::Exact}) {
    FluxImage img(200, 200, -5.0, -5.0, 0.05, 0.05); // 10 mm square: holds the whole spot
    const SplatReport r = splat_beam(beam, e, 0.0, img, so);
    INFO("evaluator " << int(e) << ": " << r.passed << " of " << r.rays << " rays, transmitted " << r.transmitted
                      << ", splatted " << r.splatted << ", image " << img.total());
    CHECK(r.passed == r.rays); // the beam is the clear aperture: every ray passes
    CHECK(r.clipped == 0);
    CHECK(std::abs(img.total() - r.transmitted) < 1e-12);
    CHECK(std::abs(r.splatted - r.transmitted) < 1e-12);
  }
  // The polynomial's total against the exact transmittance of the same beam (T to degree 3).
  FluxImage a(200, 200, -5.0, -5.0, 0.05, 0.05), b(200, 200, -5.0, -5.0, 0.05, 0.05);
  splat_beam(beam, BeamEvaluator::Polynomial, 0.0, a, so);
  const SplatReport rx = splat_beam(beam, BeamEvaluator::Exact, 0.0, b, so);
  CHECK(rx.transmitted > 0.85); // four air-glass surfaces less one cemented interface, uncoated
  CHECK(rx.transmitted < 0.95);
  CHECK(std::abs(a.total() / rx.transmitted - 1.0) < 2e-3);
  // And the two images agree where the light is (relative L1 over the image) when the
  // polynomial is accurate: degree 7 over half the aperture (docs/caustics.md, "Accuracy").
  BeamOptions o7 = o;
  o7.degree = 7;
  o7.radius_mm = 12.0;
  const Beam beam7 = build_beam(lens, o7);
  std::fill(a.flux.begin(), a.flux.end(), 0.0);
  std::fill(b.flux.begin(), b.flux.end(), 0.0);
  splat_beam(beam7, BeamEvaluator::Polynomial, 0.0, a, so);
  splat_beam(beam7, BeamEvaluator::Exact, 0.0, b, so);
  double l1 = 0;
  for (std::size_t i = 0; i < a.flux.size(); ++i) l1 += std::abs(a.flux[i] - b.flux[i]);
  INFO("relative L1 polynomial vs exact image: " << l1 / b.total());
  CHECK(l1 / b.total() < 0.01); // measured 0.0023
}

TEST_CASE("caustic: the polynomial's Jacobian footprint matches finite differences of the exact tracer",
          "[camera][caustic]") {
  // |J_poly − J_exact| / |J_exact| (Frobenius) over the beam, at the polynomial's plane and 20 mm
  // nearer the lens (straight flight, the Jacobian carried along). The Taylor series converges
  // slowly towards the rim of these fast lenses (docs/caustics.md has the table by degree), so
  // the tolerances are per lens, degree and beam radius, as measured (NT49-291 at half its
  // aperture: 0.76 % at degree 7, 10.7 % at degree 3; the biconvex at f/2: 4.2 % and 63 %).
  struct Case {
    const char* file;
    double plane, radius;
    int degree;
    double tolerance;
  };
  for (const Case c :
       {Case{"edmund-nt49-291.lens", -4.0, 12.0, 7, 0.015}, Case{"edmund-nt49-291.lens", -4.0, 12.0, 3, 0.15},
        Case{"biconvex-100.lens", 0.0, 25.0, 7, 0.06}, Case{"biconvex-100.lens", 0.0, 25.0, 3, 0.8}}) {
    BeamOptions o;
    o.degree = c.degree;
    o.plane_mm = c.plane;
    o.radius_mm = c.radius;
    const Beam beam = build_beam(lens_named(c.file), o);
    double worst = 0.0;
    for (int k = 0; k < 24; ++k) {
      const double r = c.radius * (k + 1) / 24.0, a = 2.4 * k;
      const double x0 = r * std::cos(a), y0 = r * std::sin(a);
      for (double dz : {0.0, -20.0}) {
        const BeamHit p = propagate(beam_polynomial(beam, x0, y0), dz);
        const BeamHit x = propagate(beam_exact(beam, x0, y0), dz);
        REQUIRE(x.passed);
        double diff = 0, norm = 0;
        for (int i = 0; i < 2; ++i)
          for (int j = 0; j < 2; ++j) {
            diff += std::pow(p.position_jacobian[i][j] - x.position_jacobian[i][j], 2);
            norm += std::pow(x.position_jacobian[i][j], 2);
          }
        worst = std::max(worst, std::sqrt(diff / norm));
      }
    }
    INFO(c.file << " degree " << c.degree << " beam radius " << c.radius << ": worst relative Jacobian error "
                << worst);
    CHECK(worst < c.tolerance);
  }
  // The exact central differences themselves: halving the step changes them by < 1e-6.
  const Beam beam = build_beam(lens_named("edmund-nt49-291.lens"), BeamOptions{});
  const BeamHit h1 = beam_exact(beam, 10.0, 5.0, 1e-4), h2 = beam_exact(beam, 10.0, 5.0, 5e-5);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) CHECK(std::abs(h1.position_jacobian[i][j] - h2.position_jacobian[i][j]) < 1e-6);
  // The Jacobian outputs are the derivatives of the position outputs (codegen::with_derivatives).
  const double e = 1e-5;
  const BeamHit c0 = beam_polynomial(beam, 7.0, -3.0), cx = beam_polynomial(beam, 7.0 + e, -3.0),
                cy = beam_polynomial(beam, 7.0, -3.0 + e);
  CHECK(std::abs((cx.x - c0.x) / e - c0.position_jacobian[0][0]) < 1e-5);
  CHECK(std::abs((cy.y - c0.y) / e - c0.position_jacobian[1][1]) < 1e-5);
  CHECK(std::abs((cy.x - c0.x) / e - c0.position_jacobian[0][1]) < 1e-5);
}

TEST_CASE("caustic: spherical aberration moves the waist of the biconvex lens in front of the paraxial focus",
          "[camera][caustic]") {
  const LensSystem lens = lens_named("biconvex-100.lens");
  // The lens as designed (lenses/biconvex-100.lens): EFL 100 mm, f/2, sensor at the paraxial focus.
  const frontend::ParaxialData px = frontend::paraxial_data(lens);
  CHECK(px.efl == Approx(100.0).margin(0.05));
  BeamOptions o;
  o.degree = 1;
  const Beam b1 = build_beam(lens, o);
  o.degree = 3;
  const Beam b3 = build_beam(lens, o);
  const double paraxial = axis_crossing_mm(b1, 1e-3), marginal = axis_crossing_mm(b1, b1.options.radius_mm);
  o.degree = 7;
  const Beam b7 = build_beam(lens, o);
  const BeamWaist w1 = beam_waist(b1, BeamEvaluator::Polynomial), w3 = beam_waist(b3, BeamEvaluator::Polynomial),
                  w7 = beam_waist(b7, BeamEvaluator::Polynomial), wx = beam_waist(b3, BeamEvaluator::Exact);
  INFO("paraxial " << paraxial << ", marginal " << marginal << ", waist degree 1 " << w1.z_mm << " (rms " << w1.rms_mm
                   << "), degree 3 " << w3.z_mm << " (rms " << w3.rms_mm << "), degree 7 " << w7.z_mm << " (rms "
                   << w7.rms_mm << "), exact " << wx.z_mm << " (rms " << wx.rms_mm << ") mm behind the last vertex");
  CHECK(std::abs(w1.z_mm - paraxial) < 1e-6); // first order: every ray meets at the paraxial focus
  CHECK(w1.rms_mm < 1e-9);
  CHECK(marginal < wx.z_mm); // the rim rays cross first, the waist lies between
  CHECK(wx.z_mm < paraxial - 1.0);
  // Degree 3 gets most of the shift (paraxial focus − exact waist), degree 7 nearly all of it.
  const double shift = paraxial - wx.z_mm;
  CHECK(std::abs(w3.z_mm - wx.z_mm) < 0.15 * shift);
  CHECK(std::abs(w7.z_mm - wx.z_mm) < 0.01 * shift);
  CHECK(std::abs(w3.rms_mm / wx.rms_mm - 1.0) < 0.25);
  CHECK(std::abs(w7.rms_mm / wx.rms_mm - 1.0) < 0.02);

  // The side view: every column holds the fan's transmitted flux (the view is wide enough).
  const int rays = 400;
  const FluxImage side = side_view(b3, BeamEvaluator::Polynomial, 84.0, 98.0, 5.0, 56, 200, rays);
  double fan = 0.0;
  for (int k = 0; k < rays; ++k) {
    const BeamHit h = beam_polynomial(b3, -b3.options.radius_mm + (k + 0.5) * 2 * b3.options.radius_mm / rays, 0.0);
    if (h.passed) fan += h.transmittance / rays;
  }
  double worst = 0.0;
  for (int i = 0; i < side.width; ++i) {
    double column = 0.0;
    for (int j = 0; j < side.height; ++j) column += side.at(i, j);
    worst = std::max(worst, std::abs(column / fan - 1.0));
  }
  CHECK(fan > 0.9);
  CHECK(worst < 1e-6);
}
