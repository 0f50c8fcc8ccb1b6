// Every path kernel on the OpenCL device (PoCL here) against the CPU JIT on the same rays: SPIR
// bitcode and OpenCL C, shared tables and folded constants, one and several rays per work-item.
#include "opencl_support.h"
#include "synthetic_systems.h"

#include <map>
#include <numeric>

using namespace polyc;
using namespace polyc::testing;
using runtime::opencl::CodeFormat;

namespace {

// An image path and two ghost families (one pruned, so the plan has several kernels).
std::vector<poly::PolySystem> lens_like_systems() {
  SyntheticShape shape; // 5 inputs, degree 3, 9 outputs
  std::vector<poly::PolySystem> systems;
  systems.push_back(optics_system(shape, 11, "image"));
  for (auto& g : ghost_family(6, shape, 23, 0.5)) systems.push_back(std::move(g));
  SyntheticShape high = shape;
  high.degree = 5;
  high.inputs = 4;
  high.outputs = 3;
  auto more = ghost_family(3, high, 41, 0.0);
  for (std::size_t i = 0; i < more.size(); ++i) {
    more[i].name = "deg5_" + std::to_string(i);
    systems.push_back(std::move(more[i]));
  }
  return systems;
}

const char* format_label(CodeFormat f) { return runtime::opencl::format_name(f); }

// The CPU JIT of lens_like_systems() per code shape and precision, compiled once per process
// (Catch runs a test case again for each of its sections).
const runtime::Module& reference_jit(codegen::CodeShape shape, codegen::Precision precision) {
  static std::map<std::pair<int, int>, runtime::Module> cache;
  auto key = std::make_pair(static_cast<int>(shape), static_cast<int>(precision));
  auto it = cache.find(key);
  if (it == cache.end()) {
    codegen::Options cpu;
    cpu.shape = shape;
    cpu.precision = precision;
    it = cache.emplace(key, codegen::compile_jit(lens_like_systems(), cpu)).first;
  }
  return it->second;
}

} // namespace

TEST_CASE("OpenCL kernels equal the CPU JIT's float results", "[opencl][agreement]") {
  auto* executor = executor_or_skip();
  if (!executor) return;
  const auto systems = lens_like_systems();
  codegen::Options cpu;
  cpu.precision = codegen::Precision::f32;
  for (CodeFormat format : {CodeFormat::spir, CodeFormat::opencl_c})
    for (codegen::CodeShape shape : {codegen::CodeShape::shared_tables, codegen::CodeShape::folded_constants})
      for (unsigned width : {1u, 4u}) {
        if (shape == codegen::CodeShape::folded_constants && width != 1) continue;
        cpu.shape = shape;
        const runtime::Module& reference = reference_jit(shape, cpu.precision);
        auto options = codegen::opencl::DeviceOptions::from(cpu, format);
        options.vector_width = width;
        DYNAMIC_SECTION(format_label(format)
                        << (shape == codegen::CodeShape::shared_tables ? " tables" : " folded") << " W=" << width) {
          auto image = codegen::opencl::compile_device_code(systems, options);
          REQUIRE(image.paths.size() == systems.size());
          auto program = executor->build(image);
          double max_ulps = 0;
          for (std::size_t rays : {std::size_t{1}, std::size_t{77}, std::size_t{1000}})
            for (std::uint32_t p = 0; p < systems.size(); ++p) {
              auto in = random_rays(systems[p], rays, 1000 + p);
              auto expected = jit_outputs<float>(reference, p, in);
              auto got = device_outputs<float>(*program, p, in);
              Difference d = difference(expected, got);
              INFO("path " << systems[p].name << ", " << rays << " rays");
              CHECK(d.compared == rays * systems[p].outputs.size());
              // Same operations in the same order (fmuladd, accumulator round robin,
              // pairwise sums): PoCL rounds exactly as the JIT does.
              CHECK(d.worst_ulps <= 2);
              max_ulps = std::max(max_ulps, d.worst_ulps);
            }
          WARN("largest difference from the JIT: " << max_ulps << " ulp");
        }
      }
}

TEST_CASE("OpenCL double precision equals the CPU JIT's double results", "[opencl][agreement]") {
  auto* executor = executor_or_skip();
  if (!executor) return;
  if (!executor->device().fp64) {
    WARN("SKIPPED: " << executor->device().label() << " has no double precision");
    return;
  }
  const auto systems = lens_like_systems();
  codegen::Options cpu;
  cpu.precision = codegen::Precision::f64;
  const runtime::Module& jit = reference_jit(cpu.shape, cpu.precision);
  for (CodeFormat format : {CodeFormat::spir, CodeFormat::opencl_c}) {
    auto image = codegen::opencl::compile_device_code(systems, codegen::opencl::DeviceOptions::from(cpu, format));
    REQUIRE(image.scalar == POLYC_FLOAT64);
    auto program = executor->build(image);
    for (std::uint32_t p = 0; p < systems.size(); ++p) {
      auto in = random_rays(systems[p], 300, 77 + p);
      Difference d = difference(jit_outputs<double>(jit, p, in), device_outputs<double>(*program, p, in));
      INFO(format_label(format) << " path " << systems[p].name);
      CHECK(d.worst_relative <= 1e-12);
    }
  }
}

TEST_CASE("Several paths in one run equal one run per path", "[opencl][batch]") {
  auto* executor = executor_or_skip();
  if (!executor) return;
  const auto systems = lens_like_systems();
  codegen::Options cpu;
  auto image = codegen::opencl::compile_device_code(systems,
                                                    codegen::opencl::DeviceOptions::from(cpu, CodeFormat::spir));
  REQUIRE(image.kernels.size() >= 2);
  auto program = executor->build(image);
  // The ghosts of the first family share inputs; order them so that some runs are contiguous
  // slots of one kernel (one launch) and some are not.
  std::vector<std::uint32_t> paths;
  for (std::uint32_t p = 0; p < 7; ++p) paths.push_back(p);
  std::swap(paths[2], paths[5]);
  const std::size_t rays = 333;
  auto in = random_rays(systems[0], rays, 5);
  std::size_t rows = 0;
  for (std::uint32_t p : paths) rows += systems[p].outputs.size();
  Batch<float> all(in, rows);
  program->eval(paths, all.in_ptr.data(), all.out_ptr.data(), rays);
  std::size_t row = 0;
  for (std::uint32_t p : paths) {
    auto single = device_outputs<float>(*program, p, in);
    for (std::size_t o = 0; o < single.size(); ++o, ++row) {
      INFO("path " << systems[p].name << " output " << o);
      CHECK(single[o] == all.out[row]);
    }
  }
  CHECK(row == rows);
}
