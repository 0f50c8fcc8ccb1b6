// Validity clipping (polyflare --clip-surfaces): on the Canon anamorphic a degree-3 ghost carries
// light along rays the exact tracer loses (surfaces missed, total internal reflection); with the
// aperture and radicand outputs at the lossy surfaces clipped in the rasterizer like the iris, its
// energy comes close to exact tracing's.
#include "runtime/flare/renderer.h"
#include "tools/polyflare/flare_lens.h"

#include <catch2/catch.hpp>

#include <cmath>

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

} // namespace

TEST_CASE("Anamorphic: validity clipping brings a phantom-lit ghost's energy to exact tracing's", "[polyflare][validity]") {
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
  CHECK(std::abs(p / e - 1) > 0.5); // without clipping: far off
  CHECK(std::abs(c / e - 1) < 0.15);
}

TEST_CASE("--clip-surfaces refuses a fit and surfaces out of range", "[polyflare][validity]") {
  FlareLensOptions o;
  o.ghost_list = {{3, 5}};
  o.clip = FlareLensOptions::Clip::list;
  o.clip_list = {99};
  CHECK_THROWS_WITH(load_flare_lens(kAnamorphic, o), Catch::Contains("out of range"));
  o.clip_list = {11};
  o.fit = "lsq";
  CHECK_THROWS_WITH(load_flare_lens(kAnamorphic, o), Catch::Contains("--fit"));
}
