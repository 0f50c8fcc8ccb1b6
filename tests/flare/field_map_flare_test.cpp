// Flare with field-angle direction inputs (polyflare --field-map): the path binding converts the
// light's direction cosines to the module's coordinates, exact tracing converts them back, and
// every render method gives the image of the cosines up to the polynomials' own difference;
// inputs the renderer cannot bind (the stop plane's) are refused by name.
#include "compiler/optics/field_map.h"
#include "polyc/polyc.h"
#include "runtime/flare/path_binding.h"
#include "runtime/flare/renderer.h"
#include "tools/polyflare/flare_lens.h"
#include "tools/polyflare/poly_system_evaluator.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

using namespace polyc::flare;
using namespace polyc::flare::tool;

namespace {

const std::string kTessar = std::string(POLYC_SOURCE_DIR) + "/lenses/brendel-tessar.lens";
const std::string kWideangle = std::string(POLYC_SOURCE_DIR) + "/lenses/wideangle.lens";

RenderSettings settings(const FlareLens& lens, RenderSettings::Method method) {
  RenderSettings s;
  s.film.width = 180, s.film.height = 120;
  s.film.sensor_width_mm = lens.lens().sensor.width;
  s.iris = lens.iris();
  s.method = method;
  s.raster_grid = 48;
  s.samples = 16384;
  s.seed = 5;
  s.threads = 2;
  return s;
}

RenderResult render(const FlareLens& lens, RenderSettings::Method method, const Light& light) {
  std::vector<std::size_t> all(lens.evaluator->path_count());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return FlareRenderer(*lens.evaluator, settings(lens, method)).render(all, light);
}

std::vector<PathBinding::Input> inputs(const char* a, const char* b) {
  return {{"x", 0, 10}, {"y", 0, 10}, {a, 0, 0.3}, {b, 0, 0.3}};
}

} // namespace

TEST_CASE("Binding: field-map inputs read the light's direction converted, stop-plane inputs are refused by name",
          "[polyflare][field-map]") {
  const PathBinding b = PathBinding::bind("ghost_2_5", inputs("equisolid_x", "equisolid_y"), {"x", "y"});
  CHECK(b.field_coordinates());
  CHECK(b.input_source == std::vector<int>{0, 1, 2, 3});
  const float x[] = {1, 2}, y[] = {3, 4}, dx[] = {0.3f, 0.0f}, dy[] = {0.4f, 0.0f};
  RayBatch rays;
  rays.count = 2, rays.x = x, rays.y = y, rays.dx = dx, rays.dy = dy;
  std::vector<float> scratch;
  const auto c = b.ray_components(rays, scratch);
  CHECK(c[0] == x); // positions pass through
  // equisolid: |(a, b)| = 2 sin(θ/2) at the azimuth of (dx, dy); sin θ = 0.5 here.
  const double theta = std::asin(0.5);
  CHECK(std::hypot(c[2][0], c[3][0]) == Approx(2 * std::sin(theta / 2)).epsilon(1e-6));
  CHECK(c[3][0] / c[2][0] == Approx(0.4 / 0.3).epsilon(1e-6));
  CHECK(c[2][1] == 0.0f); // the axis stays the axis
  CHECK_THAT(to_text(b), Catch::Contains("equisolid field x of the ray's (dx, dy)"));

  // Every map against the host's conversion (polyc.h, in double) over the forward hemisphere.
  std::vector<float> fx, fy;
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 40; ++j)
      if (std::hypot(i / 40.0 * 2 - 1, j / 40.0 * 2 - 1) <= 0.999)
        fx.push_back(float(i / 40.0 * 2 - 1)), fy.push_back(float(j / 40.0 * 2 - 1));
  fx.push_back(1e-6f), fy.push_back(0.0f); // the series branch near the axis
  RayBatch hemisphere;
  hemisphere.count = fx.size(), hemisphere.x = hemisphere.y = fx.data(), hemisphere.dx = fx.data(),
  hemisphere.dy = fy.data();
  for (const char* map : {"theta", "stereo", "equisolid"}) {
    const std::string xn = std::string(map) + "_x", yn = std::string(map) + "_y";
    const PathBinding m = PathBinding::bind("image", inputs(xn.c_str(), yn.c_str()), {"x", "y"});
    const auto f = m.ray_components(hemisphere, scratch);
    double worst = 0;
    int known = 1;
    for (std::size_t r = 0; r < fx.size(); ++r) {
      double ea = 0, eb = 0;
      known &= polyc_field_coordinates(xn.c_str(), fx[r], fy[r], &ea, &eb);
      worst = std::max({worst, std::abs(f[2][r] - ea) / std::max(1e-6, std::hypot(ea, eb)),
                        std::abs(f[3][r] - eb) / std::max(1e-6, std::hypot(ea, eb))});
    }
    INFO(map);
    CHECK(known == 1);
    CHECK(worst < 1e-6); // float's rounding
  }

  const PathBinding cosines = PathBinding::bind("image", inputs("dx", "dy"), {"x", "y"});
  CHECK(!cosines.field_coordinates());
  CHECK(cosines.ray_components(rays, scratch)[2] == dx); // no copy for the cosines

  CHECK_THROWS_WITH(PathBinding::bind("image", inputs("theta_x", "stereo_y"), {"x", "y"}),
                    Catch::Contains("two different coordinates") && Catch::Contains("theta_y"));
  CHECK_THROWS_WITH(
      PathBinding::bind("image", {{"stop_x", 0, 8}, {"stop_y", 0, 8}, {"dx", 0, 1}, {"dy", 0, 1}}, {"x", "y"}),
      Catch::Contains("input 'stop_x'") && Catch::Contains("--fit-plane stop") && Catch::Contains("entrance plane"));
}

TEST_CASE("Wide-angle flare in equisolid coordinates renders as in the cosines: raster, random, exact",
          "[polyflare][field-map]") {
  // The six brightest ghosts of wideangle.lens (f = 14.3 mm) for a light 21° off axis. Degree-3
  // Taylor systems in either coordinates are two truncations of one map: they differ by terms of
  // degree 4 and up in the field. Measured 2026-12-18: relative L1 0.0064 (raster), 0.035
  // (random, same seed), 0.0062 (a light 500 mm away), flux ratio 1.001; both maps are ~38 % in L1
  // and 28 % in energy from exact tracing at degree 3 on this lens, so the map moves the image far
  // less than the degree's own error. Unconverted cosines (the control) are 0.050 off. Exact
  // tracing converts the coordinates back: the same image (measured: 0).
  FlareLensOptions o;
  o.threads = 2;
  o.ghost_list = {{6, 8}, {7, 9}, {19, 21}, {19, 22}, {21, 22}, {22, 25}};
  auto cosines = load_flare_lens(kWideangle, o);
  o.field_map = "equisolid";
  auto equisolid = load_flare_lens(kWideangle, o);
  REQUIRE(equisolid->evaluator->path_count() == 6);
  CHECK(equisolid->systems()[0].inputs[2].name == "equisolid_x");
  Light light;
  light.dx = 0.3, light.dy = 0.2;
  for (RenderSettings::Method m : {RenderSettings::Method::Raster, RenderSettings::Method::Random}) {
    const RenderResult a = render(*cosines, m, light), b = render(*equisolid, m, light);
    INFO((m == RenderSettings::Method::Raster ? "raster" : "random"));
    CHECK(b.total_flux() == Approx(a.total_flux()).epsilon(0.01));
    // random: the two maps' samples land apart, so per-pixel noise (0.23 between two seeds) shows
    CHECK(relative_l1(b.image, a.image) < (m == RenderSettings::Method::Raster ? 0.015 : 0.06));
  }
  // A near light: every ray has its own direction, each converted on its own.
  Light near = light;
  near.distance_mm = 500;
  const RenderResult a = render(*cosines, RenderSettings::Method::Raster, near);
  const RenderResult b = render(*equisolid, RenderSettings::Method::Raster, near);
  CHECK(b.total_flux() == Approx(a.total_flux()).epsilon(0.01));
  CHECK(relative_l1(b.image, a.image) < 0.015);

  // The control: the same systems fed the cosines unconverted (inputs renamed dx, dy, as the
  // binding did before it knew field maps) put the ghosts elsewhere, far beyond the tolerance.
  std::vector<polyc::poly::PolySystem> unconverted = equisolid->systems();
  for (polyc::poly::PolySystem& s : unconverted) s.inputs[2].name = "dx", s.inputs[3].name = "dy";
  const PolySystemEvaluator wrong(unconverted, {});
  std::vector<std::size_t> all(wrong.path_count());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const RenderResult w = FlareRenderer(wrong, settings(*equisolid, RenderSettings::Method::Raster)).render(all, light);
  const RenderResult c = render(*cosines, RenderSettings::Method::Raster, light);
  CHECK(relative_l1(w.image, c.image) > 0.03);

  o.backend = Backend::reference;
  auto exact_equisolid = load_flare_lens(kWideangle, o);
  o.field_map = "cosines";
  auto exact_cosines = load_flare_lens(kWideangle, o);
  const RenderResult e = render(*exact_cosines, RenderSettings::Method::Raster, light);
  const RenderResult f = render(*exact_equisolid, RenderSettings::Method::Raster, light);
  CHECK(e.total_flux() > 0);
  CHECK(f.total_flux() == Approx(e.total_flux()).epsilon(1e-6));
  CHECK(relative_l1(f.image, e.image) < 1e-6);
}

TEST_CASE("Flare field maps: the interpreted back end agrees, a bad map is a clear error", "[polyflare][field-map]") {
  FlareLensOptions o;
  o.threads = 2;
  o.ghost_list = {{2, 5}, {1, 8}};
  o.field_map = "stereographic";
  auto jit = load_flare_lens(kTessar, o);
  o.backend = Backend::interpreted;
  auto interpreted = load_flare_lens(kTessar, o);
  CHECK(interpreted->evaluator->describe_path(0).find("stereographic field x") != std::string::npos);
  Light light;
  light.dx = 0.05, light.dy = 0.03;
  const RenderResult a = render(*jit, RenderSettings::Method::Raster, light);
  const RenderResult b = render(*interpreted, RenderSettings::Method::Raster, light);
  CHECK(b.total_flux() == Approx(a.total_flux()).epsilon(1e-3)); // float kernels vs double
  CHECK(relative_l1(b.image, a.image) < 0.01);                   // measured 1.2e-6

  o.field_map = "polar";
  CHECK_THROWS_WITH(load_flare_lens(kTessar, o),
                    Catch::Contains("--field-map 'polar'") && Catch::Contains("equisolid or auto"));
}
