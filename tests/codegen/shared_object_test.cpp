// Shared objects: linked from LLVM's objects, dlopen'ed through the runtime, identical to the JIT.
#include "compiler/codegen/codegen.h"
#include "eval_support.h"

#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>

using namespace polyc;
using namespace polyc::codegen;

namespace {
std::string temp_path(const std::string& name) { return (std::filesystem::path(POLYC_TEST_TMPDIR) / name).string(); }
} // namespace

TEST_CASE("the shared object computes bit for bit what the JIT computes", "[codegen][so]") {
  auto ghosts = testing::ghost_family(40, {5, 3, 9}, 77, 0.2);
  ghosts.push_back(testing::optics_system({4, 5, 4}, 8, "image"));
  for (Precision prec : {Precision::f32, Precision::f64}) {
    Options o;
    o.precision = prec;
    o.module_name = "ghosts";
    std::string so = temp_path(prec == Precision::f32 ? "ghosts_f32.so" : "ghosts_f64.so");
    CompileReport report;
    compile_shared_object(ghosts, o, so, &report);
    CHECK(report.times.link > 0);
    runtime::Module from_so = runtime::Module::open(so);
    runtime::Module from_jit = compile_jit(ghosts, o);
    REQUIRE(from_so.paths().size() == ghosts.size());
    CHECK(from_so.info().num_kernels == from_jit.info().num_kernels);
    for (std::size_t p = 0; p < ghosts.size(); p += 5) {
      auto rays = testing::random_rays(ghosts[p], 99, p);
      if (prec == Precision::f64) {
        auto a = testing::run_path<double>(from_so, from_so.paths()[p], rays);
        auto b = testing::run_path<double>(from_jit, from_jit.paths()[p], rays);
        CHECK(a == b);
        CHECK(testing::compare<double>(ghosts[p], rays, a).worst < 1e-12);
      } else {
        auto a = testing::run_path<float>(from_so, from_so.paths()[p], rays);
        auto b = testing::run_path<float>(from_jit, from_jit.paths()[p], rays);
        CHECK(a == b);
        CHECK(testing::compare<float>(ghosts[p], rays, a).worst_ulps <= testing::float_ulp_tolerance(ghosts[p]));
      }
    }
  }
}

TEST_CASE("folded-constant shared objects agree with the table-driven JIT", "[codegen][so]") {
  auto ghosts = testing::ghost_family(6, {5, 3, 9}, 5);
  Options o;
  o.precision = Precision::f64;
  o.shape = CodeShape::folded_constants;
  std::string so = temp_path("folded.so");
  compile_shared_object(ghosts, o, so);
  runtime::Module m = runtime::Module::open(so);
  CHECK(m.info().flags & POLYC_MODULE_FOLDED_CONSTANTS);
  CHECK(m.info().num_kernels == 6);
  for (std::size_t p = 0; p < ghosts.size(); ++p) {
    CHECK(m.paths()[p].table == nullptr);
    auto rays = testing::random_rays(ghosts[p], 50, p);
    auto got = testing::run_path<double>(m, m.paths()[p], rays);
    CHECK(testing::compare<double>(ghosts[p], rays, got).worst < 1e-12);
  }
}

TEST_CASE("opening something that is not a polyc module explains itself", "[codegen][so]") {
  CHECK_THROWS_WITH(runtime::Module::open(temp_path("does_not_exist.so")), Catch::Contains("cannot load polyc module"));
  // A shared object without the descriptor symbol.
  std::string libm = "libm.so.6";
  CHECK_THROWS_WITH(runtime::Module::open(libm), Catch::Contains("not a polyc module"));
}

TEST_CASE("a failing link reports the linker", "[codegen][so]") {
  auto ghosts = testing::ghost_family(1, {4, 2, 4}, 5);
  Options o;
  CHECK_THROWS_WITH(compile_shared_object(ghosts, o, temp_path("x.so"), nullptr, "polyc-no-such-linker"),
                    Catch::Contains("polyc-no-such-linker"));
  CHECK_THROWS_WITH(compile_shared_object(ghosts, o, "/nonexistent-dir/x.so"),
                    Catch::Contains("linking /nonexistent-dir/x.so"));
}
