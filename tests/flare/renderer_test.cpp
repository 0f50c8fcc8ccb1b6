// The renderer core on synthetic linear ghosts whose flux and footprint are known in closed
// form: density correction, energy vs sample count, determinism across threads, iris shapes,
// several stop passes, wavelength dependence, near lights and top-K selection.
#include "runtime/flare/renderer.h"
#include "synthetic_lens.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace polyc::flare;
using namespace polyc::flare::test;

namespace {

RenderSettings small_settings() {
  RenderSettings s;
  s.film.width = 360, s.film.height = 240, s.film.sensor_width_mm = 36.0; // 0.1 mm pixels
  s.iris = Iris(10.0);
  s.samples = 1 << 16;
  s.seed = 5;
  s.threads = 2;
  return s;
}

Light white_light(double dx = 0.0, double dy = 0.0) {
  Light l;
  l.dx = dx, l.dy = dy;
  l.spectrum = Spectrum::blackbody(6504);
  l.illuminance_lux = 1.0;
  return l;
}

double luminance_flux(const Image& im, const FilmGeometry& film) {
  const auto s = im.sum();
  return (0.2126 * s[0] + 0.7152 * s[1] + 0.0722 * s[2]) * film.pixel_area_mm2();
}

double luminance_at(const Image& im, int col, int row) {
  const double* p = im.pixel(col, row);
  return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
}

} // namespace

TEST_CASE("A linear ghost renders with its closed-form flux and irradiance", "[renderer]") {
  // Stop pass at 2 x: rays within 5 mm of the axis pass a 10 mm iris. The ghost is the disc
  // |sensor - f d| <= 0.5 * 5 mm with T = 0.01: flux = E dz T π 5², irradiance 4 E dz T.
  LinearPath p = simple_ghost("ghost_1_2");
  p.s[0] = 2.0;
  SyntheticLens lens({p});
  const Light light = white_light(0.05, -0.02);
  const double dz = std::sqrt(1 - 0.05 * 0.05 - 0.02 * 0.02);
  FlareRenderer renderer(lens, small_settings());
  const RenderResult r = renderer.render({0}, light);
  const double expected = dz * 0.01 * std::numbers::pi * 25.0;
  REQUIRE(r.paths.size() == 1);
  CHECK(r.paths[0].flux == Approx(expected).epsilon(0.005));
  CHECK(r.paths[0].pilot_flux == Approx(expected).epsilon(0.05));
  CHECK(luminance_flux(r.image, renderer.settings().film) == Approx(expected).epsilon(0.005));
  CHECK(r.paths[0].samples >= (1u << 16));
  // The pilot shrank the sampling rectangle to about the 5 mm passing disc (+ margin).
  CHECK(r.paths[0].rect_x1 - r.paths[0].rect_x0 < 14.0);
  // Centre of the ghost: sensor (f dx, f dy) = (2.5, -1.0) mm -> pixel (205, 110).
  // (Averaged over 9 x 9 pixels: single pixels carry a few percent of sampling noise.)
  double centre = 0;
  for (int j = -4; j <= 4; ++j)
    for (int i = -4; i <= 4; ++i) centre += luminance_at(r.image, 205 + i, 110 + j) / 81.0;
  CHECK(centre == Approx(4.0 * dz * 0.01).epsilon(0.01));
  CHECK(luminance_at(r.image, 205 + 30, 110) == 0.0); // outside the 25 px radius
  // White light stays white: a 6504 K blackbody is near neutral.
  const double* c = r.image.pixel(205, 110);
  CHECK(c[0] / c[1] == Approx(1.0).margin(0.06));
  CHECK(c[2] / c[1] == Approx(1.0).margin(0.06));
}

TEST_CASE("Brightness does not depend on the sample count", "[renderer]") {
  LinearPath p = simple_ghost("ghost_1_2");
  p.s[0] = 1.6;
  p.t1 = 0.02; // transmittance varying over the pupil
  SyntheticLens lens({p});
  RenderSettings s = small_settings();
  s.samples = 1 << 15;
  const RenderResult a = FlareRenderer(lens, s).render({0}, white_light(0.1));
  s.samples = 1 << 16;
  const RenderResult b = FlareRenderer(lens, s).render({0}, white_light(0.1));
  CHECK(std::abs(b.total_flux() / a.total_flux() - 1.0) < 0.01);
  // Per pixel the two differ by sampling noise only (about 8 and 16 samples per pixel).
  CHECK(relative_l1(a.image, b.image) < 0.1);
}

TEST_CASE("Renders are identical for a seed whatever the thread count", "[renderer]") {
  LinearPath p = simple_ghost("ghost_1_2"), q = simple_ghost("ghost_2_5", 3);
  p.s[0] = 2.0;
  q.m = 0.8, q.f = -30.0, q.s[1] = 1.5;
  q.info.uses_wavelength = true, q.chroma = 0.01;
  SyntheticLens lens({p, q});
  RenderSettings s = small_settings();
  s.samples = 20000;
  s.tile = 700;
  s.threads = 1;
  const RenderResult one = FlareRenderer(lens, s).render({0, 1}, white_light(0.03, 0.04));
  s.threads = 3;
  const RenderResult three = FlareRenderer(lens, s).render({0, 1}, white_light(0.03, 0.04));
  CHECK(relative_l1(one.image, three.image) == 0.0);
  CHECK(one.total_flux() == three.total_flux());
  // Nor on the batch size (the random streams belong to fixed blocks of samples).
  s.tile = 1 << 16;
  const RenderResult big = FlareRenderer(lens, s).render({0, 1}, white_light(0.03, 0.04));
  CHECK(relative_l1(big.image, one.image) == 0.0);
  s.seed = 6;
  const RenderResult other = FlareRenderer(lens, s).render({0, 1}, white_light(0.03, 0.04));
  CHECK(relative_l1(one.image, other.image) > 0.0);
  CHECK(other.total_flux() == Approx(one.total_flux()).epsilon(0.01));
}

TEST_CASE("The pilot's sampling rectangle is unbiased", "[renderer]") {
  LinearPath p = simple_ghost("ghost_1_2");
  p.s[0] = 3.0;
  p.g[0] = 40.0; // the passing region moves off-centre with the light's direction
  SyntheticLens lens({p});
  RenderSettings s = small_settings();
  const Light light = white_light(0.08, 0.05);
  const RenderResult fitted = FlareRenderer(lens, s).render({0}, light);
  s.fit_domain = false;
  s.samples = 1 << 18; // the full disc wastes most samples: give it more
  const RenderResult full = FlareRenderer(lens, s).render({0}, light);
  CHECK(fitted.total_flux() == Approx(full.total_flux()).epsilon(0.01));
  CHECK(fitted.paths[0].rect_x0 > full.paths[0].rect_x0);
}

TEST_CASE("A polygonal iris passes its area's share of the light", "[renderer]") {
  LinearPath p = simple_ghost("ghost_1_2");
  p.s[0] = 2.0;
  SyntheticLens lens({p});
  RenderSettings s = small_settings();
  const RenderResult circle = FlareRenderer(lens, s).render({0}, white_light());
  s.iris = Iris(10.0, 6, 15.0);
  const RenderResult hex = FlareRenderer(lens, s).render({0}, white_light());
  CHECK(hex.total_flux() / circle.total_flux() == Approx(s.iris.area() / Iris(10.0).area()).epsilon(0.005));
}

TEST_CASE("Every stop pass is tested", "[renderer]") {
  // Passes at 1x, 2.5x, 1.25x: the second one limits the entrance radius to 4 mm.
  LinearPath p = simple_ghost("ghost_1_2", 3);
  p.s[0] = 1.0, p.s[1] = 2.5, p.s[2] = 1.25;
  SyntheticLens lens({p});
  const RenderResult r = FlareRenderer(lens, small_settings()).render({0}, white_light());
  CHECK(r.total_flux() == Approx(0.01 * std::numbers::pi * 16.0).epsilon(0.005));
}

TEST_CASE("Wavelength-dependent paths disperse but keep the flux", "[renderer]") {
  LinearPath p = simple_ghost("ghost_1_2");
  p.s[0] = 2.0;
  p.info.uses_wavelength = true;
  p.chroma = 0.02; // 0.02 mm per nm: red lands right of blue
  SyntheticLens lens({p});
  const RenderResult r = FlareRenderer(lens, small_settings()).render({0}, white_light());
  CHECK(r.total_flux() == Approx(0.01 * std::numbers::pi * 25.0).epsilon(0.005));
  double red = 0, blue = 0, wr = 0, wb = 0;
  for (int j = 0; j < r.image.height(); ++j)
    for (int i = 0; i < r.image.width(); ++i) {
      const double* c = r.image.pixel(i, j);
      red += c[0] * i, wr += c[0], blue += c[2] * i, wb += c[2];
    }
  // The CMF-weighted mean wavelengths of R and B differ by ~150 nm: about 30 px apart.
  CHECK(red / wr - blue / wb > 20.0);
}

TEST_CASE("A near light: diverging rays and inverse-square irradiance", "[renderer]") {
  LinearPath p = simple_ghost("ghost_1_2");
  p.s[0] = 2.0;
  SyntheticLens lens({p});
  Light light = white_light();
  light.distance_mm = 100.0;
  const RenderResult near = FlareRenderer(lens, small_settings()).render({0}, light);
  // E ∫_{ρ<5} (D/r)³ dA = 2π E D² (1 - D / sqrt(D² + 25)).
  const double d = 100.0;
  CHECK(near.total_flux() ==
        Approx(0.01 * 2 * std::numbers::pi * d * d * (1 - d / std::sqrt(d * d + 25))).epsilon(0.005));
  light.distance_mm = 1e8;
  const RenderResult far = FlareRenderer(lens, small_settings()).render({0}, light);
  const RenderResult inf = FlareRenderer(lens, small_settings()).render({0}, white_light());
  CHECK(far.total_flux() == Approx(inf.total_flux()).epsilon(1e-4));
}

TEST_CASE("Top-K keeps the brightest paths by the pilot's estimate", "[renderer]") {
  LinearPath a = simple_ghost("ghost_1_2"), b = simple_ghost("ghost_1_3"), c = simple_ghost("ghost_2_3");
  a.t0 = 0.01, b.t0 = 0.001, c.t0 = 0.1;
  SyntheticLens lens({a, b, c});
  FlareRenderer renderer(lens, small_settings());
  const auto survey = renderer.survey({0, 1, 2}, white_light());
  CHECK(brightest_paths(survey, 2) == std::vector<std::size_t>{0, 2});
  CHECK(brightest_paths(survey, 9) == std::vector<std::size_t>{0, 1, 2});
}

TEST_CASE("Bad scenes are errors, not NaN images", "[renderer]") {
  SyntheticLens lens({simple_ghost("ghost_1_2")});
  FlareRenderer renderer(lens, small_settings());
  CHECK_THROWS_WITH(renderer.render({0}, white_light(0.9, 0.9)), Catch::Contains("unit disc"));
  CHECK_THROWS(renderer.render({3}, white_light()));
  Light dark = white_light();
  dark.spectrum = Spectrum::monochromatic(1500); // infrared: no luminance
  CHECK_THROWS_WITH(renderer.render({0}, dark), Catch::Contains("no luminance"));
}
