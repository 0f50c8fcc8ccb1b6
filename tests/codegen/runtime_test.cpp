// The runtime over a JIT module: parallel evaluation, and the ABI's struct layout.
#include "compiler/codegen/codegen.h"
#include "eval_support.h"

#include <catch2/catch.hpp>

#include <cstddef>
#include <thread>

using namespace polyc;

static_assert(sizeof(polyc_input) == 24);
static_assert(sizeof(polyc_path) == 96);                  // version 2: + method, max_error, rms_error, error_rays
static_assert(offsetof(polyc_path, flops_per_ray) == 60); // the version-1 fields keep their offsets
static_assert(offsetof(polyc_path, method) == 64);
static_assert(offsetof(polyc_path, max_error) == 72);
static_assert(offsetof(polyc_path, rms_error) == 80);
static_assert(offsetof(polyc_path, error_rays) == 88);
static_assert(sizeof(polyc_kernel) == 64);
static_assert(sizeof(polyc_module) == 64);

TEST_CASE("evaluation from many threads at once equals serial evaluation", "[codegen][runtime]") {
  auto ghosts = testing::ghost_family(4, {5, 3, 9}, 66);
  runtime::Module m = codegen::compile_jit(ghosts, codegen::Options{});
  const std::size_t n = 10007;
  for (std::size_t p = 0; p < 4; ++p) {
    const polyc_path& path = m.paths()[p];
    auto rays = testing::random_rays(ghosts[p], n, p);
    auto serial = testing::run_path<float>(m, path, rays);
    std::vector<std::vector<float>> in(5, std::vector<float>(n));
    for (int v = 0; v < 5; ++v)
      for (std::size_t r = 0; r < n; ++r) in[v][r] = static_cast<float>(rays[v][r]);
    std::vector<std::vector<float>> out(9, std::vector<float>(n));
    std::vector<const void*> ip;
    std::vector<void*> op;
    for (auto& v : in) ip.push_back(v.data());
    for (auto& v : out) op.push_back(v.data());
    m.eval_parallel(path, ip.data(), op.data(), n, 3);
    CHECK(out == serial);
  }
  // Independent paths on independent threads.
  std::vector<std::thread> threads;
  std::vector<int> ok(4, 0);
  for (int p = 0; p < 4; ++p)
    threads.emplace_back([&, p] {
      auto rays = testing::random_rays(ghosts[p], 500, 40 + p);
      auto got = testing::run_path<float>(m, m.paths()[p], rays);
      ok[p] = testing::compare<float>(ghosts[p], rays, got).worst_ulps <= testing::float_ulp_tolerance(ghosts[p]);
    });
  for (auto& t : threads) t.join();
  CHECK(ok == std::vector<int>(4, 1));
}

TEST_CASE("a Module copy keeps the JIT alive", "[codegen][runtime]") {
  runtime::Module copy;
  {
    auto ghosts = testing::ghost_family(1, {4, 2, 4}, 1);
    runtime::Module m = codegen::compile_jit(ghosts, codegen::Options{});
    copy = m;
  }
  REQUIRE(copy);
  CHECK(copy.paths().size() == 1);
  float x = 1, y = 2, dx = 0.1f, dy = 0.2f, o[4];
  const float* in[] = {&x, &y, &dx, &dy};
  float* out[] = {o, o + 1, o + 2, o + 3};
  copy.eval(copy.paths()[0], in, out, 1);
  CHECK(std::isfinite(o[0]));
}

TEST_CASE("the ABI's names of paths and outputs are written and parsed by one definition", "[runtime][abi]") {
  CHECK(names::stop_output(3, 'y') == "stop3_y");
  CHECK(names::ghost_path(2, 17) == "ghost_2_17");
  CHECK(names::jacobian_output("x", "lambda") == "jac_x_lambda");
  int pass = 0, i = 0, j = 0;
  char axis = 0;
  CHECK(polyc_parse_stop_output("stop12_x", &pass, &axis));
  CHECK((pass == 12 && axis == 'x'));
  for (const char* bad : {"stop0_x", "stop1_z", "stop1_xy", "stop_x", "stop1", "T"})
    CHECK_FALSE(polyc_parse_stop_output(bad, &pass, &axis));
  CHECK(polyc_parse_ghost_path("ghost_1_8", &i, &j));
  CHECK((i == 1 && j == 8));
  for (const char* bad : {"image", "ghost_1", "ghost_1_8_", "ghost_0_3", "ghost:1,8"})
    CHECK_FALSE(polyc_parse_ghost_path(bad, &i, &j));
  CHECK(names::is_ghost_path(names::ghost_path(4, 5)));
  CHECK(names::is_stop_output(names::stop_output(1, 'x')));
  CHECK_FALSE(names::is_stop_output(POLYC_OUTPUT_T));
}
