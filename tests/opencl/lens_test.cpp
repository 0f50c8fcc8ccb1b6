// Per bundled lens (one test case each, from lenses/*.lens): every path the paths stage builds
// at degree 3 (image path and all two-bounce ghosts), run as SPIR and as OpenCL C on the OpenCL
// device, equals the CPU JIT's float results on the same rays.
#include "compiler/driver/driver.h"
#include "frontend/load.h"
#include "opencl_support.h"

#include <random>

using namespace polyc;
using namespace polyc::testing;
using runtime::opencl::CodeFormat;

namespace {

// `n` rays with every input uniform over its normalized domain |u| <= 1 (SoA, physical units).
std::vector<std::vector<double>> rays_for(const poly::PolySystem& s, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<std::vector<double>> rays(s.inputs.size(), std::vector<double>(n));
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t v = 0; v < s.inputs.size(); ++v) rays[v][r] = s.inputs[v].offset + s.inputs[v].scale * u(rng);
  return rays;
}

void check_lens(const std::string& name) {
  auto* executor = executor_or_skip();
  if (!executor) return;
  const std::string file = std::string(POLYC_LENS_DIR) + "/" + name + ".lens";
  driver::Options po;
  po.scene.degree = 3;
  po.scene.image_path = po.scene.ghosts = true;
  po.threads = 2;
  const driver::Compilation model = driver::compile(frontend::load_lens(file), po);
  const auto& systems = model.systems;
  REQUIRE(!systems.empty());

  codegen::Options cpu;
  cpu.precision = codegen::Precision::f32;
  runtime::Module jit = codegen::compile_jit(systems, cpu);
  const std::size_t rays = 67; // not a multiple of any vector width or work-group size
  std::vector<std::vector<std::vector<float>>> expected(systems.size());
  std::vector<std::vector<std::vector<double>>> inputs(systems.size());
  for (std::size_t p = 0; p < systems.size(); ++p) {
    inputs[p] = rays_for(systems[p], rays, 17 + p);
    expected[p] = jit_outputs<float>(jit, p, inputs[p]);
  }
  for (CodeFormat format : {CodeFormat::spir, CodeFormat::opencl_c}) {
    auto image = codegen::opencl::compile_device_code(systems, codegen::opencl::DeviceOptions::from(cpu, format));
    runtime::opencl::BuildTimes times;
    auto program = executor->build(image, &times);
    double worst = 0;
    std::size_t compared = 0;
    for (std::uint32_t p = 0; p < systems.size(); ++p) {
      Difference d = difference(expected[p], device_outputs<float>(*program, p, inputs[p]));
      INFO(name << " " << runtime::opencl::format_name(format) << " path " << systems[p].name);
      CHECK(d.worst_ulps <= 4);
      worst = std::max(worst, d.worst_ulps);
      compared += d.compared;
    }
    WARN(name << ": " << systems.size() << " paths in " << image.kernels.size() << " kernels, "
              << runtime::opencl::format_name(format) << " build " << times.create + times.build << " s + first run "
              << times.first_run << " s; " << compared << " values, largest difference from the JIT " << worst
              << " ulp");
  }
}

} // namespace

#define POLYC_LENS_CASE(lens) \
  TEST_CASE("Every path of " lens " on OpenCL equals the CPU JIT", "[opencl][lens]") { check_lens(lens); }
#include "lens_cases.inc"
