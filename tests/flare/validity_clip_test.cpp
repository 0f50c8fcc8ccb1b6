// Validity clipping (polyflare --clip-surfaces): on the Canon anamorphic a degree-3 ghost carries
// light along rays the exact tracer loses (surfaces missed, total internal reflection); with the
// domain, order and radicand outputs at the lossy surfaces clipped in the rasterizer like the
// iris, its energy comes close to exact tracing's.
#include "runtime/flare/renderer.h"
#include "tools/polyflare/flare_lens.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace polyc::flare;
using namespace polyc::flare::tool;

namespace {

const std::string kAnamorphic = std::string(POLYC_SOURCE_DIR) + "/lenses/canon-anamorphic-42.lens";

double raster_flux(const FlareLens& lens, const Light& light) {
  RenderSettings s;
  s.film.width = 120, s.film.height = 120;
  s.film.sensor_width_mm = lens.lens().sensor.width;
  s.iris = lens.iris();
  s.method = RenderSettings::Method::Raster;
  s.raster_grid = 48;
  s.raster_wavelengths = 2;
  return FlareRenderer(*lens.evaluator, s).render({0}, light).total_flux();
}

// sensor = −0.5 (x, y), the stop pass at (x, y), and (with `margin`) one validity margin x − 3:
// the rays with x < 3 are lost. Linear, so clipping at its zero crossing is exact.
class HalfLostLens : public PathEvaluator {
public:
  explicit HalfLostLens(bool margin) {
    info_.name = "ghost_1_2";
    info_.stop_passes = 1;
    info_.margins = margin ? 1 : 0;
  }
  std::size_t path_count() const override { return 1; }
  const PathInfo& path(std::size_t) const override { return info_; }
  EntranceDisc entrance(std::size_t) const override { return {0, 0, 20}; }
  std::string describe() const override { return "half lost"; }
  void evaluate(std::size_t, const RayBatch& r, const PathOutputs& o) const override {
    for (std::size_t k = 0; k < r.count; ++k) {
      o.sensor_x[k] = -0.5f * r.x[k], o.sensor_y[k] = -0.5f * r.y[k];
      o.stop_x[0][k] = r.x[k], o.stop_y[0][k] = r.y[k];
      o.transmittance[k] = 0.01f;
      o.valid[k] = 1;
      if (info_.margins && o.margin[0]) o.margin[0][k] = r.x[k] - 3.0f;
    }
  }

private:
  PathInfo info_;
};

} // namespace

TEST_CASE("Raster: a linear validity margin cuts the iris disc at its zero crossing exactly", "[raster][validity]") {
  RenderSettings s;
  s.film.width = 240, s.film.height = 240, s.film.sensor_width_mm = 24.0;
  s.iris = Iris(10.0);
  s.method = RenderSettings::Method::Raster;
  s.raster_grid = 29; // cell edges nowhere near x = 3
  Light light;
  const double whole = FlareRenderer(HalfLostLens(false), s).render({0}, light).total_flux();
  const double cut = FlareRenderer(HalfLostLens(true), s).render({0}, light).total_flux();
  // The part of the radius-10 disc with x >= 3.
  const double share = (100 * std::acos(0.3) - 3 * std::sqrt(91.0)) / (100 * std::numbers::pi);
  REQUIRE(whole > 0);
  CHECK(cut / whole == Approx(share).epsilon(2e-3));
}

TEST_CASE("Anamorphic: validity clipping brings a phantom-lit ghost's energy to exact tracing's",
          "[polyflare][validity]") {
  Light light;
  light.dx = 0.05, light.dy = 0.03;
  FlareLensOptions o;
  o.degree = 3;
  o.ghost_list = {{3, 5}};
  o.light = light;
  const auto plain = load_flare_lens(kAnamorphic, o);
  o.clip = FlareLensOptions::Clip::automatic;
  const auto clipped = load_flare_lens(kAnamorphic, o);
  CHECK(!clipped->clip_report.empty());
  CHECK(clipped->evaluator->path(0).margins > 0);
  o.clip = FlareLensOptions::Clip::none;
  o.backend = Backend::reference;
  const auto exact = load_flare_lens(kAnamorphic, o);
  const double p = raster_flux(*plain, light), c = raster_flux(*clipped, light), e = raster_flux(*exact, light);
  INFO("flux: plain " << p << ", clipped " << c << ", exact " << e);
  REQUIRE(e > 0);
  // Measured (48² grid, 2 wavelengths): 2.60× exact without clipping, 1.10× with it (16 margins).
  CHECK(p / e > 2.0);
  CHECK(std::abs(c / e - 1) < 0.2);
}

TEST_CASE("polyflare clip surfaces: a fit and surfaces out of range are refused", "[polyflare][validity]") {
  FlareLensOptions o;
  o.ghost_list = {{3, 5}};
  o.clip = FlareLensOptions::Clip::list;
  o.clip_list = {99};
  CHECK_THROWS_WITH(load_flare_lens(kAnamorphic, o), Catch::Contains("out of range"));
  o.clip_list = {11};
  o.fit = "lsq";
  CHECK_THROWS_WITH(load_flare_lens(kAnamorphic, o), Catch::Contains("--fit"));
}
