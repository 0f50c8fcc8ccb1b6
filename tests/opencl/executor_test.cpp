// The executor: device choice, the program cache (and refits that reuse built code), build
// logs and rejected formats as errors, batches of unusual sizes.
#include "opencl_support.h"
#include "synthetic_systems.h"

using namespace polyc;
using namespace polyc::testing;
using runtime::opencl::CodeFormat;

namespace {

std::vector<poly::PolySystem> small_systems(std::uint64_t seed = 1) {
  SyntheticShape shape;
  shape.degree = 2;
  return ghost_family(3, shape, seed, 0.0);
}

} // namespace

TEST_CASE("Devices are listed and chosen by index or name", "[opencl][device]") {
  auto* executor = executor_or_skip();
  if (!executor) return;
  auto devices = runtime::opencl::list_devices();
  REQUIRE(!devices.empty());
  const auto& d = executor->device();
  INFO(d.label());
  CHECK(!d.name.empty());
  CHECK(runtime::opencl::select_device("").label() == devices.front().label());
  CHECK(runtime::opencl::select_device("0").platform == 0);
  CHECK(runtime::opencl::select_device(std::to_string(d.platform) + ":" + std::to_string(d.device)).name == d.name);
  CHECK(runtime::opencl::select_device(d.name.substr(0, 6)).name.substr(0, 6) == d.name.substr(0, 6));
  CHECK_THROWS_WITH(runtime::opencl::select_device("no-such-device-anywhere"),
                    Catch::Contains("no device matches") && Catch::Contains(devices.front().name));
  CHECK_THROWS_WITH(runtime::opencl::select_device("99:0"), Catch::Contains("no device '99:0'"));
  if (d.version.find("PoCL") != std::string::npos) {
    // What the issue states about Debian's PoCL 3.1, which the design relies on.
    CHECK(d.spir);
    CHECK(runtime::opencl::preferred_format(d) == CodeFormat::spir);
  }
}

TEST_CASE("Programs are built once and refits reuse the built code", "[opencl][cache]") {
  auto* executor = executor_or_skip();
  if (!executor) return;
  auto systems = small_systems(1);
  codegen::Options cpu;
  auto options = codegen::opencl::DeviceOptions::from(cpu, CodeFormat::spir);
  options.module_name = "cache_test";
  auto image = codegen::opencl::compile_device_code(systems, options);
  runtime::opencl::BuildTimes first, second, refit_times;
  auto a = executor->build(image, &first);
  auto b = executor->build(image, &second);
  CHECK(!first.cached);
  CHECK(second.cached);
  CHECK(second.build == 0.0);

  // Same structure, other coefficients: the same code, new tables.
  auto refit = small_systems(2);
  auto refit_image = codegen::opencl::compile_device_code(refit, options);
  REQUIRE(refit_image.code == image.code);
  auto c = executor->build(refit_image, &refit_times);
  CHECK(refit_times.cached);
  runtime::Module jit = codegen::compile_jit(refit, cpu);
  auto in = random_rays(refit[1], 64, 3);
  CHECK(difference(jit_outputs<float>(jit, 1, in), device_outputs<float>(*c, 1, in)).worst_ulps <= 2);
  CHECK(device_outputs<float>(*a, 1, in) != device_outputs<float>(*c, 1, in));
}

TEST_CASE("Build failures report the build log", "[opencl][errors]") {
  auto* executor = executor_or_skip();
  if (!executor) return;
  runtime::opencl::ProgramImage bad;
  bad.name = "broken";
  bad.format = CodeFormat::opencl_c;
  bad.code = "kernel void polyc_k0(global float* out) { out[0] = undeclared_thing; }\n";
  CHECK_THROWS_WITH(executor->build(bad), Catch::Contains("building the OpenCL C program 'broken'") &&
                                              Catch::Contains("build log") && Catch::Contains("undeclared_thing"));
  // A kernel the image names but the code lacks.
  auto image = codegen::opencl::compile_device_code(small_systems(), {});
  image.kernels[0].name = "polyc_missing";
  CHECK_THROWS_WITH(executor->build(image), Catch::Contains("polyc_missing"));
}

TEST_CASE("Formats a device does not take are refused with advice", "[opencl][errors]") {
  auto* executor = executor_or_skip();
  if (!executor) return;
  const auto& d = executor->device();
  codegen::opencl::DeviceOptions o;
  o.format = CodeFormat::spirv;
  auto image = codegen::opencl::compile_device_code(small_systems(), o);
  if (d.il) {
    // A runtime that takes IL: SPIR-V must then run like the others.
    auto program = executor->build(image);
    auto systems = small_systems();
    runtime::Module jit = codegen::compile_jit(systems, {});
    auto in = random_rays(systems[0], 50, 9);
    CHECK(difference(jit_outputs<float>(jit, 0, in), device_outputs<float>(*program, 0, in)).worst_ulps <= 2);
  } else {
    CHECK_THROWS_WITH(executor->build(image), Catch::Contains("does not take SPIR-V") && Catch::Contains("--target="));
  }
}

TEST_CASE("Batches of zero, one and uneven numbers of rays", "[opencl][batch]") {
  auto* executor = executor_or_skip();
  if (!executor) return;
  auto systems = small_systems();
  runtime::Module jit = codegen::compile_jit(systems, {});
  codegen::opencl::DeviceOptions o;
  o.vector_width = 8;
  auto program = executor->build(codegen::opencl::compile_device_code(systems, o));
  for (std::size_t n : {0, 1, 7, 8, 9, 65, 513}) {
    auto in = random_rays(systems[2], n, n);
    auto got = device_outputs<float>(*program, 2, in);
    auto want = jit_outputs<float>(jit, 2, in);
    INFO(n << " rays");
    CHECK(difference(want, got).worst_ulps <= 2);
    CHECK(got == want);
  }
  CHECK_THROWS_WITH(program->eval(99, nullptr, nullptr, 1), Catch::Contains("out of range"));
}
