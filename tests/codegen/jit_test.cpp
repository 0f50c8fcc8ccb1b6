// JIT against the interpreted reference: double within 1e-12, float within a few ulp, for both
// code shapes, every vector width, -O levels, instruction selectors, chunked kernels and tails.
#include "compiler/codegen/codegen.h"
#include "eval_support.h"

#include <catch2/catch.hpp>

using namespace polyc;
using namespace polyc::codegen;
using polyc::testing::SyntheticShape;

namespace {

// Worst agreement over all paths of a module on `n` random rays; for float the ulps are
// divided by each path's tolerance, so a result below 1 passes.
template <class T>
testing::Agreement check_module(const std::vector<poly::PolySystem>& systems, const Options& o, std::size_t n = 203) {
  runtime::Module m = compile_jit(systems, o);
  REQUIRE(m.paths().size() == systems.size());
  testing::Agreement worst;
  for (std::size_t p = 0; p < systems.size(); ++p) {
    auto rays = testing::random_rays(systems[p], n, 1000 + p);
    const polyc_path& path = m.paths()[p];
    REQUIRE(std::string(path.name) == systems[p].name);
    auto got = testing::run_path<T>(m, path, rays);
    auto a = testing::compare<T>(systems[p], rays, got);
    worst.worst = std::max(worst.worst, a.worst);
    worst.worst_ulps = std::max(worst.worst_ulps, a.worst_ulps / testing::float_ulp_tolerance(systems[p]));
    worst.rms_ulps = std::max(worst.rms_ulps, a.rms_ulps);
  }
  return worst;
}

Options options(Precision p, CodeShape shape = CodeShape::shared_tables) {
  Options o;
  o.precision = p;
  o.shape = shape;
  return o;
}

} // namespace

TEST_CASE("JIT agrees with the reference: double within 1e-12, float within a few ulp", "[codegen][jit]") {
  auto ghosts = testing::ghost_family(12, {5, 3, 9}, 21, 0.5);
  auto image = testing::optics_system({6, 5, 9}, 3, "image");
  ghosts.push_back(image);
  for (CodeShape shape : {CodeShape::shared_tables, CodeShape::folded_constants}) {
    INFO("shape " << (shape == CodeShape::shared_tables ? "tables" : "folded"));
    auto d = check_module<double>(ghosts, options(Precision::f64, shape));
    CHECK(d.worst < 1e-12);
    auto f = check_module<float>(ghosts, options(Precision::f32, shape));
    INFO("float worst " << f.worst_ulps << " of the tolerance, rms " << f.rms_ulps << " ulp");
    CHECK(f.worst_ulps <= 1.0);
    CHECK(f.rms_ulps < 2.0);
  }
}

TEST_CASE("every vector width, including scalar code, gives the same results", "[codegen][jit]") {
  auto systems = testing::ghost_family(3, {4, 4, 5}, 8);
  for (unsigned w : {1u, 2u, 4u, 8u, 16u}) {
    INFO("width " << w);
    Options f = options(Precision::f32);
    f.vector_width = w;
    CHECK(check_module<float>(systems, f, 37).worst_ulps <= 1.0);
    if (w <= 8) {
      Options d = options(Precision::f64);
      d.vector_width = w;
      CHECK(check_module<double>(systems, d, 37).worst < 1e-12);
    }
  }
}

TEST_CASE("ray counts around the vector width exercise the staged tail", "[codegen][jit]") {
  auto systems = testing::ghost_family(1, {5, 3, 9}, 13);
  Options o = options(Precision::f64);
  runtime::Module m = compile_jit(systems, o);
  const unsigned w = m.info().vector_width;
  for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{w - 1}, std::size_t{w}, std::size_t{w + 1},
                        std::size_t{3 * w + 5}, std::size_t{1000}}) {
    INFO("count " << n);
    auto rays = testing::random_rays(systems[0], n, n + 1);
    auto got = testing::run_path<double>(m, m.paths()[0], rays); // throws on writes past n
    CHECK(testing::compare<double>(systems[0], rays, got).worst < 1e-12);
  }
}

TEST_CASE("optimization levels and instruction selectors agree", "[codegen][jit]") {
  auto systems = testing::ghost_family(2, {5, 3, 9}, 17);
  for (int level : {0, 1, 2, 3})
    for (bool fast : {false, true}) {
      INFO("-O" << level << (fast ? " FastISel" : " SelectionDAG"));
      Options o = options(Precision::f64);
      o.opt_level = level;
      o.fast_isel = fast;
      CHECK(check_module<double>(systems, o, 41).worst < 1e-12);
    }
}

TEST_CASE("large kernels split into chunk functions stay exact", "[codegen][jit]") {
  auto systems = std::vector{testing::optics_system({6, 7, 9}, 5, "image")};
  for (WalkChoice walk : {WalkChoice::automatic, WalkChoice::monomials, WalkChoice::horner})
    for (unsigned max_ops : {100u, 2500u}) {
      // Horner at 100 operations: subtrees above 25 nodes split into their children's.
      INFO("max ops " << max_ops << ", walk " << static_cast<int>(walk));
      Options o = options(Precision::f64);
      o.max_function_ops = max_ops;
      o.walk = walk;
      CompileReport report;
      runtime::Module m = compile_jit(systems, o, &report);
      if (max_ops == 100) CHECK(report.functions > 20);
      auto rays = testing::random_rays(systems[0], 77, 3);
      auto got = testing::run_path<double>(m, m.paths()[0], rays);
      CHECK(testing::compare<double>(systems[0], rays, got).worst < 1e-12);
    }
}

TEST_CASE("the Horner walk is exact on sparse and many-output patterns, scalar and vector", "[codegen][jit]") {
  // Pruned ghosts (nodes without a term of their own), one output (a single trie), 1 and W lanes,
  // coefficient tables and folded constants.
  const std::vector<std::vector<poly::PolySystem>> modules = {
      testing::ghost_family(3, {5, 5, 9}, 31, 0.5),
      {testing::optics_system({6, 5, 9}, 8, "sparse", 0.3)},
      {testing::optics_system({4, 6, 1}, 9, "one")},
  };
  for (const auto& systems : modules)
    for (unsigned width : {1u, 0u})
      for (CodeShape shape : {CodeShape::shared_tables, CodeShape::folded_constants}) {
        INFO(systems[0].name << ", width " << width << (shape == CodeShape::folded_constants ? ", folded" : ""));
        Options o = options(Precision::f64, shape);
        o.walk = WalkChoice::horner;
        o.vector_width = width;
        const std::string plan = describe_plan(systems, o);
        CHECK(plan.find("Horner: ") != std::string::npos);
        CHECK(plan.find("multi-path entry") == std::string::npos); // it walks the monomials
        CHECK(check_module<double>(systems, o, 45).worst < 1e-12);
      }
}

TEST_CASE("accumulator count does not change results beyond rounding", "[codegen][jit]") {
  auto systems = testing::ghost_family(2, {5, 5, 1}, 23); // one output: latency-bound
  for (unsigned acc : {1u, 2u, 4u}) {
    Options o = options(Precision::f64);
    o.accumulators = acc;
    CHECK(check_module<double>(systems, o, 50).worst < 1e-12);
  }
}

TEST_CASE("the JIT module describes itself through the C ABI", "[codegen][jit]") {
  auto ghosts = testing::ghost_family(30, {5, 3, 9}, 2);
  Options o = options(Precision::f32);
  o.module_name = "anamorphic";
  CompileReport report;
  runtime::Module m = compile_jit(ghosts, o, &report);
  const polyc_module& info = m.info();
  CHECK(info.abi_version == POLYC_ABI_VERSION);
  CHECK(info.scalar == POLYC_FLOAT32);
  CHECK(std::string(info.name) == "anamorphic");
  CHECK(info.num_paths == 30);
  CHECK(info.num_kernels == 1);
  CHECK(report.kernels == 1);
  CHECK(report.paths == 30);
  const polyc_path& p = m.path("ghost_1_4");
  CHECK(p.num_inputs == 5);
  CHECK(std::string(p.inputs[4].name) == "lambda");
  CHECK(p.inputs[4].offset == 550.0);
  CHECK(p.inputs[4].scale == 170.0);
  CHECK(std::string(p.output_names[8]) == "T");
  CHECK(p.table != nullptr);
  CHECK(p.num_terms == 144);
  const polyc_kernel& k = m.kernel_of(p);
  CHECK(k.num_terms == 144);
  CHECK(k.table_length == 10 + 144);
  CHECK(k.output_begin[9] == 144);
  CHECK(p.flops_per_ray == k.flops_per_ray);
  CHECK(polyc_find_output(&p, "stop2_y") == 7);
  // Systems that carry no measurement describe themselves as Taylor, not measured.
  CHECK(std::string(p.method) == "taylor");
  CHECK(p.max_error < 0);
  CHECK(p.rms_error < 0);
  CHECK(p.error_rays == 0);
  CHECK_FALSE(polyc_path_measured(&p));
  CHECK_FALSE(runtime::accuracy(p).measured());
  CHECK_THROWS_WITH(m.path("ghost_99_100"), Catch::Contains("no path 'ghost_99_100'"));
  // A module evaluates one precision; the wrong buffers are refused, not reinterpreted.
  std::vector<const double*> in(5, nullptr);
  std::vector<double*> out(9, nullptr);
  CHECK_THROWS_WITH(m.eval(p, in.data(), out.data(), 0), Catch::Contains("module evaluates float"));
}

TEST_CASE("each path's measured accuracy travels into the module", "[codegen][jit]") {
  auto ghosts = testing::ghost_family(3, {5, 3, 9}, 7);
  ghosts[0].accuracy = {"minimax", 8.4990123456789e-04, 4.507e-04, 20000};
  ghosts[2].accuracy = {"taylor", 0.3134, 0.1217, 2000};
  for (Precision precision : {Precision::f32, Precision::f64}) {
    runtime::Module m = compile_jit(ghosts, options(precision));
    const polyc_path& p0 = m.paths()[0];
    CHECK(std::string(p0.method) == "minimax");
    CHECK(p0.max_error == 8.4990123456789e-04); // doubles in any module precision: exact
    CHECK(p0.rms_error == 4.507e-04);
    CHECK(p0.error_rays == 20000);
    CHECK(polyc_path_measured(&p0));
    CHECK_FALSE(polyc_path_measured(&m.paths()[1]));
    const runtime::PathAccuracy a2 = runtime::accuracy(m.paths()[2]);
    CHECK(a2.method == "taylor");
    CHECK(a2.measured());
    CHECK(a2.max_error == 0.3134);
    CHECK(a2.rms_error == 0.1217);
    CHECK(a2.rays == 2000);
  }
}

TEST_CASE("a host can refit: its own table for a kernel's pattern", "[codegen][jit]") {
  auto ghosts = testing::ghost_family(2, {5, 3, 9}, 31);
  runtime::Module m = compile_jit(ghosts, options(Precision::f64));
  const polyc_path& p0 = m.paths()[0];
  const polyc_kernel& k = m.kernel_of(p0);
  // Build ghost 1's table from its PolySystem using only the ABI's pattern description.
  const poly::PolySystem& s = ghosts[1];
  std::vector<double> table;
  for (const auto& v : s.inputs) table.push_back(1.0 / v.scale), table.push_back(-v.offset / v.scale);
  for (std::uint32_t o = 0; o < k.num_outputs; ++o)
    for (std::uint32_t t = k.output_begin[o]; t < k.output_begin[o + 1]; ++t) {
      double c = 0;
      for (const poly::Term& term : s.outputs[o].terms)
        if (std::equal(term.exponents.begin(), term.exponents.begin() + k.num_inputs, k.exponents + t * k.num_inputs))
          c = term.coefficient;
      table.push_back(c);
    }
  REQUIRE(table.size() == k.table_length);
  auto rays = testing::random_rays(s, 20, 9);
  std::vector<const void*> in;
  std::vector<std::vector<double>> out(9, std::vector<double>(20));
  std::vector<void*> op;
  for (auto& r : rays) in.push_back(r.data());
  for (auto& o : out) op.push_back(o.data());
  k.eval(in.data(), op.data(), 20, table.data());
  CHECK(testing::compare<double>(s, rays, out).worst < 1e-12);
}

TEST_CASE("many paths on the same rays: eval_paths equals path-by-path evaluation", "[codegen][jit][paths]") {
  auto ghosts = testing::ghost_family(37, {5, 3, 9}, 12, 0.3);
  ghosts.push_back(testing::optics_system({4, 3, 4}, 3, "image")); // another kernel
  for (Precision prec : {Precision::f64, Precision::f32}) {
    for (unsigned block : {4u, 16u, 1000u}) {
      Options o = options(prec);
      o.block_monomials = block;
      runtime::Module m = compile_jit(ghosts, o);
      REQUIRE(m.kernel_of(m.paths()[0]).eval_paths != nullptr);
      for (std::size_t n : {std::size_t{0}, std::size_t{5}, std::size_t{333}}) {
        INFO("block " << block << ", rays " << n);
        auto rays = testing::random_rays(ghosts[0], n, 77);
        // Every path but the last (4 inputs) shares the first 4 input arrays; give all 5.
        std::vector<std::uint32_t> which;
        for (std::uint32_t p = 0; p < ghosts.size(); ++p) which.push_back(p);
        std::vector<std::vector<double>> in_d = rays;
        std::vector<std::vector<float>> in_f;
        for (auto& r : rays) in_f.emplace_back(r.begin(), r.end());
        std::vector<const void*> in;
        for (std::size_t v = 0; v < 5; ++v)
          in.push_back(prec == Precision::f64 ? static_cast<const void*>(in_d[v].data()) : in_f[v].data());
        std::size_t total_outputs = 0;
        for (auto& g : ghosts) total_outputs += g.outputs.size();
        std::vector<std::vector<double>> out_d(total_outputs, std::vector<double>(n + 1, -7));
        std::vector<std::vector<float>> out_f(total_outputs, std::vector<float>(n + 1, -7));
        std::vector<void*> out;
        for (std::size_t o = 0; o < total_outputs; ++o)
          out.push_back(prec == Precision::f64 ? static_cast<void*>(out_d[o].data()) : out_f[o].data());
        m.eval_paths(which, in.data(), out.data(), n);
        std::size_t base = 0;
        for (std::size_t p = 0; p < ghosts.size(); ++p) {
          std::vector<std::vector<double>> got;
          for (std::size_t o = 0; o < ghosts[p].outputs.size(); ++o) {
            if (prec == Precision::f64) {
              CHECK(out_d[base + o][n] == -7); // nothing written past count
              got.emplace_back(out_d[base + o].begin(), out_d[base + o].end() - 1);
            } else {
              CHECK(out_f[base + o][n] == -7);
              got.emplace_back(out_f[base + o].begin(), out_f[base + o].end() - 1);
            }
          }
          base += ghosts[p].outputs.size();
          std::vector<std::vector<double>> path_rays(rays.begin(), rays.begin() + ghosts[p].inputs.size());
          if (prec == Precision::f64) {
            CHECK(testing::compare<double>(ghosts[p], path_rays, got).worst < 1e-12);
          } else {
            std::vector<std::vector<float>> gf;
            for (auto& g : got) gf.emplace_back(g.begin(), g.end());
            CHECK(testing::compare<float>(ghosts[p], path_rays, gf).worst_ulps <=
                  testing::float_ulp_tolerance(ghosts[p]));
          }
        }
      }
    }
  }
}

TEST_CASE("16-register targets: broadcast tables and tiled chunks agree with the reference", "[codegen][jit][avx2]") {
  // -avx512f gives the AVX2 code (16 ymm registers, no broadcast operands) on any x86 host with
  // AVX2, so these shapes are tested on AVX-512 machines too. Sizes: a small path, the 9-output
  // ghost, slots far beyond 16 registers (12 outputs x 2 and 9 outputs x 4 accumulators), and
  // image paths of degree 4 and 5 (chunked, so tiled).
  struct Case {
    SyntheticShape shape;
    unsigned accumulators;
    int paths;
    const char* shape_line;
  };
  const char* broadcast = "table broadcast into vectors per call";
  const char* tiled = "tiled: each function over 64 ray vectors";
  const Case cases[] = {
      {{4, 2, 3}, 0, 2, broadcast}, {{5, 3, 9}, 0, 3, broadcast}, {{5, 3, 12}, 2, 2, broadcast},
      {{5, 3, 9}, 4, 2, broadcast}, {{6, 4, 9}, 0, 1, tiled},     {{6, 5, 9}, 0, 1, tiled},
  };
  const bool runs_here = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  for (const Case& c : cases) {
    auto systems = testing::ghost_family(c.paths, c.shape, 31 + c.shape.outputs);
    for (Precision p : {Precision::f32, Precision::f64}) {
      Options o = options(p);
      o.features = "+avx2,+fma,-avx512f";
      o.accumulators = c.accumulators;
      INFO("inputs " << c.shape.inputs << ", degree " << c.shape.degree << ", outputs " << c.shape.outputs
                     << ", accumulators " << c.accumulators << (p == Precision::f64 ? ", double" : ", float"));
      const std::string plan = describe_plan(systems, o);
      CHECK(plan.find("16 vector registers") != std::string::npos);
      CHECK(plan.find(c.shape_line) != std::string::npos);
      if (!runs_here) continue; // AVX2 code cannot run on this host; the plan is still checked
      if (p == Precision::f64) {
        CHECK(check_module<double>(systems, o).worst < 1e-12);
      } else {
        auto f = check_module<float>(systems, o);
        CHECK(f.worst_ulps <= 1.0);
        CHECK(f.rms_ulps < 2.0);
      }
    }
  }
  if (!runs_here) return;
  // Tiled kernels: counts around the vector width and the tile (64 vectors), the tail staged.
  auto image = std::vector{testing::optics_system({6, 5, 9}, 7, "image")};
  Options o = options(Precision::f64);
  o.features = "+avx2,+fma,-avx512f";
  runtime::Module m = compile_jit(image, o);
  const std::size_t w = m.info().vector_width;
  for (std::size_t n : {std::size_t{0}, std::size_t{1}, w - 1, w, 64 * w, 64 * w + 1, 129 * w + 3}) {
    INFO("count " << n);
    auto rays = testing::random_rays(image[0], n, n + 5);
    auto got = testing::run_path<double>(m, m.paths()[0], rays); // throws on writes past n
    CHECK(testing::compare<double>(image[0], rays, got).worst < 1e-12);
  }
}

TEST_CASE("16-register targets: eval_paths on two ray vectors per step equals the reference", "[codegen][jit][avx2]") {
  // The paired shape (outputs in groups of accumulators for both vectors) with 9 and 12 outputs.
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) return; // AVX2 code cannot run here
  for (int outputs : {9, 12}) {
    auto ghosts = testing::ghost_family(6, {5, 3, outputs}, 40 + outputs, 0.3);
    Options o = options(Precision::f64);
    o.features = "+avx2,+fma,-avx512f";
    o.block_monomials = 1000; // one block: the paired shape
    runtime::Module m = compile_jit(ghosts, o);
    REQUIRE(m.kernel_of(m.paths()[0]).eval_paths != nullptr);
    const std::size_t w = m.info().vector_width;
    for (std::size_t n : {std::size_t{1}, 2 * w, 2 * w + 1, 7 * w + 3}) {
      INFO(outputs << " outputs, rays " << n);
      auto rays = testing::random_rays(ghosts[0], n, 90 + n);
      std::vector<const void*> in;
      for (auto& r : rays) in.push_back(r.data());
      std::vector<std::vector<double>> out(ghosts.size() * outputs, std::vector<double>(n + 1, -7));
      std::vector<void*> out_ptr;
      for (auto& v : out) out_ptr.push_back(v.data());
      std::vector<std::uint32_t> which;
      for (std::uint32_t p = 0; p < ghosts.size(); ++p) which.push_back(p);
      m.eval_paths(which, in.data(), out_ptr.data(), n);
      for (std::size_t p = 0; p < ghosts.size(); ++p) {
        std::vector<std::vector<double>> got;
        for (int k = 0; k < outputs; ++k) {
          const auto& v = out[p * outputs + k];
          CHECK(v[n] == -7); // nothing written past count
          got.emplace_back(v.begin(), v.end() - 1);
        }
        CHECK(testing::compare<double>(ghosts[p], rays, got).worst < 1e-12);
      }
    }
  }
}

TEST_CASE("16-register shapes give the same bits as the scalar kernel", "[codegen][jit][avx2]") {
  // Per output the terms are added in the same depth-first order with one accumulator in every
  // shape (the scalar kernel, the table broadcast per call, the tiled chunks, eval_paths on two
  // ray vectors), and every multiply-add is fused: the float results must be equal, not close.
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) return; // AVX2 code cannot run here
  // The tiled kernel walks Horner tries by default there (the scalar kernel is told to), and the
  // monomials when asked.
  struct Case {
    std::vector<poly::PolySystem> systems;
    WalkChoice walk;
  };
  const Case cases[] = {
      {testing::ghost_family(4, {5, 3, 9}, 77, 0.3), WalkChoice::automatic},    // table broadcast, eval_paths paired
      {{testing::optics_system({6, 5, 9}, 5, "image")}, WalkChoice::automatic}, // tiled chunks, Horner
      {{testing::optics_system({6, 5, 9}, 5, "image")}, WalkChoice::monomials}, // tiled chunks, monomials
  };
  for (const auto& [systems, walk] : cases) {
    Options wide = options(Precision::f32);
    wide.features = "+avx2,+fma,-avx512f";
    wide.block_monomials = 1000; // one block: the paired eval_paths
    wide.walk = walk;
    const bool horner = describe_plan(systems, wide).find("Horner: ") != std::string::npos;
    CHECK(horner == (systems.size() == 1 && walk == WalkChoice::automatic));
    Options scalar = wide;
    scalar.vector_width = 1;
    if (horner) scalar.walk = WalkChoice::horner;
    runtime::Module mw = compile_jit(systems, wide);
    runtime::Module ms = compile_jit(systems, scalar);
    const std::size_t n = 66 * mw.info().vector_width + 5; // two tiles (64 vectors), pairs, a tail
    auto rays = testing::random_rays(systems[0], n, 4242);
    std::size_t compared = 0;
    for (std::size_t p = 0; p < systems.size(); ++p) {
      INFO(systems.size() << " paths, path " << p);
      auto got = testing::run_path<float>(mw, mw.paths()[p], rays);
      auto want = testing::run_path<float>(ms, ms.paths()[p], rays);
      for (std::size_t o = 0; o < got.size(); ++o)
        for (std::size_t r = 0; r < n; ++r, ++compared)
          if (got[o][r] != want[o][r])
            FAIL("output " << o << ", ray " << r << ": " << got[o][r] << " vs " << want[o][r]);
    }
    CHECK(compared == systems.size() * 9 * n);
    if (systems.size() > 1) {
      REQUIRE(mw.kernel_of(mw.paths()[0]).eval_paths != nullptr);
      // eval_paths on all paths at once: the same bits as each path alone.
      std::vector<std::vector<float>> in(rays.size(), std::vector<float>(n));
      std::vector<const void*> ip;
      for (std::size_t v = 0; v < rays.size(); ++v) {
        for (std::size_t r = 0; r < n; ++r) in[v][r] = static_cast<float>(rays[v][r]);
        ip.push_back(in[v].data());
      }
      std::vector<std::vector<float>> out(systems.size() * 9, std::vector<float>(n));
      std::vector<void*> op;
      for (auto& v : out) op.push_back(v.data());
      std::vector<std::uint32_t> which;
      for (std::uint32_t p = 0; p < systems.size(); ++p) which.push_back(p);
      mw.eval_paths(which, ip.data(), op.data(), n);
      std::size_t equal = 0;
      for (std::size_t p = 0; p < systems.size(); ++p) {
        auto want = testing::run_path<float>(ms, ms.paths()[p], rays);
        for (std::size_t o = 0; o < 9; ++o)
          for (std::size_t r = 0; r < n; ++r, ++equal)
            if (out[p * 9 + o][r] != want[o][r]) FAIL("eval_paths path " << p << ", output " << o << ", ray " << r);
      }
      CHECK(equal == systems.size() * 9 * n);
    }
  }
}

TEST_CASE("16-register kernels take any count with the scalar kernel's bits", "[codegen][jit][avx2]") {
  // A tiled call runs its last rays zero-padded as one more vector of the last tile; with
  // small_calls, calls of fewer than 4 ray vectors go to the direct form (each coefficient
  // broadcast at its multiply-add) instead.
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) return; // AVX2 code cannot run here
  struct Case {
    std::vector<poly::PolySystem> systems;
    bool small_calls;
  };
  const Case cases[] = {
      {testing::ghost_family(2, {5, 3, 9}, 78, 0.3), false},    // table broadcast per call
      {testing::ghost_family(2, {5, 3, 9}, 78, 0.3), true},     // and its direct form
      {{testing::optics_system({6, 5, 9}, 5, "image")}, false}, // tiled chunks (Horner)
      {{testing::optics_system({6, 5, 9}, 5, "image")}, true},  // and their direct form
  };
  for (const Case& c : cases) {
    const std::vector<poly::PolySystem>& systems = c.systems;
    Options wide = options(Precision::f32);
    wide.features = "+avx2,+fma,-avx512f";
    wide.small_calls = c.small_calls;
    Options scalar = wide;
    scalar.vector_width = 1;
    if (describe_plan(systems, wide).find("Horner: ") != std::string::npos) scalar.walk = WalkChoice::horner;
    runtime::Module mw = compile_jit(systems, wide);
    runtime::Module ms = compile_jit(systems, scalar);
    REQUIRE(mw.info().vector_width == 8);
    const bool direct = describe_plan(systems, wide).find("fewer than 4 ray vectors direct") != std::string::npos;
    CHECK(direct == c.small_calls);
    // 1, 7, 8, 9, 31 rays: direct with small_calls; from 32 the table broadcast, with rays left
    // over beside full vectors (517 = 64 vectors + 5: alone in a second tile; 1029: in a third)
    // or none (512).
    for (std::size_t n : {1u, 7u, 8u, 9u, 31u, 32u, 63u, 71u, 512u, 517u, 1029u}) {
      INFO(systems.size() << " paths, " << n << " rays" << (c.small_calls ? ", small_calls" : ""));
      auto rays = testing::random_rays(systems[0], n, 1000 + n);
      auto got = testing::run_path<float>(mw, mw.paths()[0], rays); // throws if it writes past n
      auto want = testing::run_path<float>(ms, ms.paths()[0], rays);
      std::size_t equal = 0;
      for (std::size_t o = 0; o < 9; ++o)
        for (std::size_t r = 0; r < n; ++r) equal += got[o][r] == want[o][r];
      CHECK(equal == 9 * n);
    }
    // No rays: nothing read, nothing written.
    std::vector<float> guard(9, -12345.0f);
    std::vector<float*> outs;
    for (float& g : guard) outs.push_back(&g);
    std::vector<const float*> ins(systems[0].inputs.size(), nullptr);
    mw.eval(mw.paths()[0], ins.data(), outs.data(), 0);
    for (float g : guard) CHECK(g == -12345.0f);
  }
}
