// polyflare --device opencl with field-angle inputs: the OpenCL evaluator reads the light's
// direction through the same binding conversion as the JIT, so the two render the same image
// (docs/flare.md, "Fits and field coordinates"). Here rather than in flare_test: PoCL's threads
// and LeakSanitizer do not mix (CMakeLists.txt).
#include "opencl_support.h"

#include "runtime/flare/renderer.h"
#include "tools/polyflare/flare_lens.h"
#include "tools/polyflare/opencl_evaluator.h"

using namespace polyc::flare;
using namespace polyc::flare::tool;

TEST_CASE("OpenCL flare in equisolid coordinates renders as the JIT does", "[opencl][flare]") {
  if (!polyc::testing::executor_or_skip()) return;
  FlareLensOptions o;
  o.threads = 2;
  o.ghost_list = {{2, 5}, {1, 8}, {6, 7}};
  o.field_map = "equisolid";
  auto jit = load_flare_lens(std::string(POLYC_LENS_DIR) + "/brendel-tessar.lens", o);
  const OpenClEvaluator device(jit->systems(), "");
  CHECK(device.describe_path(0).find("equisolid field x of the ray's (dx, dy)") != std::string::npos);
  RenderSettings s;
  s.film.width = 120, s.film.height = 80;
  s.film.sensor_width_mm = jit->lens().sensor.width;
  s.iris = jit->iris();
  s.raster_grid = 48;
  s.threads = 2;
  Light light;
  light.dx = 0.15, light.dy = 0.09;
  const std::vector<std::size_t> all = {0, 1, 2};
  const RenderResult a = FlareRenderer(*jit->evaluator, s).render(all, light);
  s.tile = 1u << 16;
  const RenderResult b = FlareRenderer(device, s).render(all, light);
  REQUIRE(a.total_flux() > 0);
  // the same float kernels (SPIR on PoCL) on the same converted inputs: measured identical
  CHECK(b.total_flux() == Approx(a.total_flux()).epsilon(1e-4));
  CHECK(relative_l1(b.image, a.image) < 1e-4);
}
