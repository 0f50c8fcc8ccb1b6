// Fake flare (fake_flare.h, the paper's Fig. 10): the map is the Fig. 7 term groups with the
// drawn coefficients, a seed gives the same ghosts and the same image, another seed others, and
// a ghost's energy is its T times the entrance area its iris passes lets through.
#include "runtime/flare/fake_flare.h"
#include "runtime/flare/renderer.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace polyc::flare;

namespace {

FakeFlareSettings fake_settings(std::uint64_t seed, int ghosts) {
  FakeFlareSettings f;
  f.seed = seed;
  f.ghosts = ghosts;
  f.entrance = {0.5, -0.25, 8.0};
  f.field = 0.1;
  f.iris_radius_mm = 6.0;
  f.sensor_half_width_mm = 18.0;
  return f;
}

RenderSettings film_settings() {
  RenderSettings s;
  s.film.width = 240, s.film.height = 160, s.film.sensor_width_mm = 36.0;
  s.iris = Iris(6.0, 7, 10.0);
  s.method = RenderSettings::Method::Raster;
  s.raster_grid = 32;
  s.threads = 2;
  return s;
}

Light light_at(double dx, double dy, Spectrum spectrum = Spectrum::blackbody(5500)) {
  Light l;
  l.dx = dx, l.dy = dy;
  l.spectrum = std::move(spectrum);
  return l;
}

std::vector<std::size_t> all_paths(const PathEvaluator& e) {
  std::vector<std::size_t> v(e.path_count());
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = k;
  return v;
}

} // namespace

TEST_CASE("Fake flare: each ghost is the Fig. 7 groups with its coefficients", "[fake]") {
  const FakeFlareSettings f = fake_settings(7, 64);
  const FakeFlareEvaluator fake(nullptr, f);
  REQUIRE(fake.path_count() == 64);
  int used[FakeGhost::kGroups] = {};
  for (const FakeGhost& g : fake.ghosts()) {
    int groups = 0;
    for (int q = 0; q < FakeGhost::kGroups; ++q) groups += g.alpha[std::size_t(q)] != 0, used[q] += g.alpha[q] != 0;
    CHECK(groups >= 1);
    CHECK(std::abs(g.a) >= 0.04);
    CHECK(std::abs(g.a) <= 0.7);
  }
  for (int q = 0; q < FakeGhost::kGroups; ++q) CHECK(used[q] > 10); // every group is drawn

  // One ray through ghost 3, against the paper's formulas written out here.
  const std::size_t index = 3;
  const FakeGhost& g = fake.ghosts()[index];
  const float x = 3.1f, y = -1.7f, dx = 0.04f, dy = 0.07f, nm = 640.0f;
  float sx, sy, t, s0x[1], s0y[1], s1x[1], s1y[1];
  std::uint8_t valid;
  PathOutputs o;
  o.sensor_x = &sx, o.sensor_y = &sy, o.transmittance = &t, o.valid = &valid;
  o.stop_x[0] = s0x, o.stop_y[0] = s0y, o.stop_x[1] = s1x, o.stop_y[1] = s1y;
  fake.evaluate(index, {1, &x, &y, &dx, &dy, &nm}, o);
  const double rx = (x - 0.5) / 8.0, ry = (y + 0.25) / 8.0, px = dx / 0.1, py = dy / 0.1, l = (nm - 580.0) / 200.0;
  auto c = [&](double v, int s) { return v * (1 + g.slope[std::size_t(s)] * l); };
  const double expected = c(g.a, 0) * rx + c(g.b, 1) * px + c(g.alpha[0], 2) * rx * (rx * rx + ry * ry) +
                          c(g.alpha[1], 3) * (3 * rx * px * px + 2 * ry * px * py + rx * py * py) +
                          c(g.alpha[2], 4) * (3 * rx * rx * px + 2 * rx * ry * py + ry * ry * px) +
                          c(g.alpha[3], 5) * px * (px * px + py * py);
  CHECK(sx == Approx(18.0 * expected).epsilon(1e-5));
  CHECK(s0x[0] == Approx(6.0 * (g.m[0] * rx + g.e[0] * px)).epsilon(1e-5));
  CHECK(t > 0);
  CHECK(valid == 1);
}

TEST_CASE("Fake flare: the same seed gives the same image, another seed another", "[fake]") {
  const RenderSettings s = film_settings();
  const Light l = light_at(0.03, -0.02);
  const FakeFlareEvaluator a(nullptr, fake_settings(42, 12)), b(nullptr, fake_settings(42, 12)),
      c(nullptr, fake_settings(43, 12));
  const RenderResult ra = FlareRenderer(a, s).render(all_paths(a), l);
  const RenderResult rb = FlareRenderer(b, s).render(all_paths(b), l);
  const RenderResult rc = FlareRenderer(c, s).render(all_paths(c), l);
  CHECK(ra.total_flux() > 0);
  CHECK(ra.image.data() == rb.image.data());
  CHECK(relative_l1(rc.image, ra.image) > 0.5);
  // A longer list starts with the same ghosts: ghost k depends on (seed, k) only.
  const FakeFlareEvaluator longer(nullptr, fake_settings(42, 20));
  CHECK(longer.ghosts()[11].a == a.ghosts()[11].a);
  CHECK(longer.ghosts()[11].alpha == a.ghosts()[11].alpha);
}

TEST_CASE("Fake flare: a ghost's energy is T times the entrance area the iris passes", "[fake]") {
  // Light along the axis: every stop pass is m_p · r · iris, so with a circular iris the rays
  // through r < 1 / max m_p pass, and all of them land on a large film.
  const FakeFlareSettings f = fake_settings(5, 6);
  const FakeFlareEvaluator fake(nullptr, f);
  RenderSettings s = film_settings();
  s.iris = Iris(f.iris_radius_mm);
  s.film.sensor_width_mm = 400.0, s.film.width = 400, s.film.height = 300;
  const double nm = 520.0;
  for (std::size_t k = 0; k < fake.ghosts().size(); ++k) {
    const FakeGhost& g = fake.ghosts()[k];
    const double m = g.stop_passes == 2 ? std::max(g.m[0], g.m[1]) : g.m[0];
    const double radius = f.entrance.radius / m; // circle of radius 1/m in r, mm at the entrance
    const double t = g.t0 * (1 + g.tint_depth * std::cos(2 * std::numbers::pi * (nm - g.tint_nm) / g.tint_period_nm));
    const RenderResult r = FlareRenderer(fake, s).render({k}, light_at(0, 0, Spectrum::monochromatic(nm)));
    INFO("ghost " << k << ", " << g.stop_passes << " stop passes");
    CHECK(r.total_flux() == Approx(t * std::numbers::pi * radius * radius).epsilon(2e-3));
  }
}
