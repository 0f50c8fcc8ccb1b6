// The interpreted-PolySystem back end: name mapping, normalization, errors, and that it renders
// the same image as the same map written by hand.
#include "polyc/polyc.h"
#include "runtime/flare/renderer.h"
#include "synthetic_lens.h"
#include "tools/polyflare/poly_system_evaluator.h"

#include <catch2/catch.hpp>

using namespace polyc;
using namespace polyc::flare;
using namespace polyc::flare::tool;

namespace {

poly::Term term(double c, int ex, int ey, int edx, int edy, int el = 0) {
  poly::Term t;
  t.coefficient = c;
  t.exponents = {std::uint8_t(ex), std::uint8_t(ey), std::uint8_t(edx), std::uint8_t(edy), std::uint8_t(el)};
  return t;
}

// The PolySystem form of test::LinearPath with m, f, one stop pass at s x, T = t0 + t1 ρ²/R²,
// in normalized variables u = p / scale (R = 20 mm, direction scale 0.2).
poly::PolySystem linear_ghost_system(const test::LinearPath& p, bool with_lambda) {
  poly::PolySystem s;
  s.name = p.info.name;
  s.degree = 2;
  const double R = p.disc.radius, D = 0.2;
  s.inputs = {{"x", 0, R}, {"y", 0, R}, {"dx", 0, D}, {"dy", 0, D}};
  if (with_lambda) s.inputs.push_back({"lambda", 550, 200});
  s.outputs.push_back({"x", {term(p.m * R, 1, 0, 0, 0), term(p.f * D, 0, 0, 1, 0)}});
  if (with_lambda) s.outputs.back().terms.push_back(term(p.chroma * 200, 0, 0, 0, 0, 1));
  s.outputs.push_back({"y", {term(p.m * R, 0, 1, 0, 0), term(p.f * D, 0, 0, 0, 1)}});
  s.outputs.push_back({"stop1_x", {term(p.s[0] * R, 1, 0, 0, 0)}});
  s.outputs.push_back({"stop1_y", {term(p.s[0] * R, 0, 1, 0, 0)}});
  s.outputs.push_back({"T", {term(p.t0, 0, 0, 0, 0), term(p.t1, 2, 0, 0, 0), term(p.t1, 0, 2, 0, 0)}});
  return s;
}

} // namespace

TEST_CASE("PolySystem interface is read by names", "[poly-evaluator]") {
  test::LinearPath p = test::simple_ghost("ghost_3_7");
  const PolySystemEvaluator e({linear_ghost_system(p, true)});
  REQUIRE(e.path_count() == 1);
  CHECK(e.path(0).name == "ghost_3_7");
  CHECK(e.path(0).ghost_i == 3);
  CHECK(e.path(0).ghost_j == 7);
  CHECK(e.path(0).stop_passes == 1);
  CHECK(e.path(0).uses_wavelength);
  CHECK(e.entrance(0).radius == 20.0);
  CHECK(e.describe() == "interpreted polynomials, degree 2");
  int a = 0, b = 0;
  CHECK_FALSE(polyc_parse_ghost_path("image", &a, &b));
  CHECK_FALSE(polyc_parse_ghost_path("ghost_3_7x", &a, &b));
  CHECK(polyc_parse_ghost_path("ghost_3_7", &a, &b));
  CHECK((a == 3 && b == 7));
  const std::string binding = e.describe_path(0);
  CHECK_THAT(binding, Catch::Contains("path ghost_3_7") && Catch::Contains("input lambda   <- ray wavelength") &&
                          Catch::Contains("-> transmittance"));
}

TEST_CASE("PolySystem interface errors name the path and the variable", "[poly-evaluator]") {
  test::LinearPath p = test::simple_ghost("ghost_1_2");
  poly::PolySystem zoomed = linear_ghost_system(p, false);
  zoomed.inputs.push_back({"zoom", 0.5, 0.5});
  CHECK_THROWS_WITH(PolySystemEvaluator({zoomed}), Catch::Contains("ghost_1_2") && Catch::Contains("'zoom'"));
  CHECK_NOTHROW(PolySystemEvaluator({zoomed}, {{"zoom", 0.25}}));
  poly::PolySystem no_y = linear_ghost_system(p, false);
  no_y.outputs.erase(no_y.outputs.begin() + 1);
  CHECK_THROWS_WITH(PolySystemEvaluator({no_y}), Catch::Contains("sensor outputs"));
  poly::PolySystem half_stop = linear_ghost_system(p, false);
  half_stop.outputs.erase(half_stop.outputs.begin() + 3);
  CHECK_THROWS_WITH(PolySystemEvaluator({half_stop}), Catch::Contains("stop pass 1"));
}

TEST_CASE("Interpreted PolySystem renders like the hand-written map", "[poly-evaluator]") {
  test::LinearPath p = test::simple_ghost("ghost_1_2");
  p.s[0] = 2.0, p.t1 = 0.005, p.chroma = 0.01;
  p.info.uses_wavelength = true;
  const test::SyntheticLens direct({p});
  const PolySystemEvaluator poly({linear_ghost_system(p, true)});
  RenderSettings s;
  s.film.width = 200, s.film.height = 150, s.film.sensor_width_mm = 20;
  s.iris = Iris(10.0, 7, 10.0);
  s.samples = 1 << 14;
  Light light;
  light.dx = 0.03;
  const RenderResult a = FlareRenderer(direct, s).render({0}, light);
  const RenderResult b = FlareRenderer(poly, s).render({0}, light);
  CHECK(b.total_flux() == Approx(a.total_flux()).epsilon(1e-5));
  CHECK(relative_l1(b.image, a.image) < 1e-4);
}
