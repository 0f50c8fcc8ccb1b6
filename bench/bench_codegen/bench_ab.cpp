// Throwaway A/B harness: the same image path compiled under several POLYC_AB settings (read by
// the code generator at compile time), timed interleaved in one process.
//   bench_ab DEGREE ROUNDS SETTING...      (SETTING: a POLYC_AB value, "-" for none)
#include "bench_codegen_support.h"
#include "compiler/codegen/codegen.h"
#include "synthetic_systems.h"

#include <cstring>
#include <fstream>
#include <vector>

using namespace polyc;
using namespace polyc::bench;

int main(int argc, char** argv) {
  if (argc < 4) return 2;
  int degree = std::atoi(argv[1]);
  int rounds = std::atoi(argv[2]);
  if (std::getenv("AB_FAMILY")) { // eval_paths over bench_eval's 861 ghosts, one output buffer for all
    auto ghosts = testing::ghost_family(861, {5, degree, 9}, 42);
    const std::size_t n = 1024;
    auto rays = testing::random_rays(ghosts[0], n, 5);
    std::vector<std::vector<float>> in, out(9, std::vector<float>(n));
    std::vector<const void*> ip;
    for (auto& r : rays) in.emplace_back(r.begin(), r.end());
    for (auto& v : in) ip.push_back(v.data());
    std::vector<void*> op;
    for (std::size_t p = 0; p < ghosts.size(); ++p)
      for (auto& v : out) op.push_back(v.data());
    std::vector<std::uint32_t> all;
    for (std::uint32_t p = 0; p < ghosts.size(); ++p) all.push_back(p);
    std::vector<runtime::Module> ms;
    std::vector<double> best;
    for (int a = 3; a < argc; ++a) {
      if (std::strcmp(argv[a], "-") == 0) unsetenv("POLYC_AB");
      else setenv("POLYC_AB", argv[a], 1);
      codegen::Options o;
      o.block_monomials = 64;
      ms.push_back(codegen::compile_jit(ghosts, o));
      best.push_back(1e300);
    }
    unsetenv("POLYC_AB");
    for (int r = 0; r < rounds; ++r)
      for (std::size_t v = 0; v < ms.size(); ++v)
        best[v] = std::min(best[v], best_cpu(3, [&] { ms[v].eval_paths(all, ip.data(), op.data(), n); }));
    for (std::size_t v = 0; v < ms.size(); ++v)
      std::printf("%-24s %8.3f ns/ray/path  %.3f vs first\n", argv[v + 3], best[v] * 1e9 / (n * ghosts.size()),
                  best[v] / best[0]);
    return 0;
  }
  const bool ghost = std::getenv("AB_GHOST") != nullptr; // the 5-input ghost of bench_eval's ghost table
  std::vector<poly::PolySystem> one{ghost ? testing::ghost_family(1, {5, degree, 9}, 2012)[0]
                                          : testing::optics_system({6, degree, 9}, 99, "image")};
  const std::size_t n = std::getenv("AB_N") ? std::strtoul(std::getenv("AB_N"), nullptr, 10) : 1024;
  auto rays = testing::random_rays(one[0], n, 5);
  std::vector<std::vector<float>> in;
  std::vector<const void*> ip;
  for (auto& r : rays) in.emplace_back(r.begin(), r.end());
  for (auto& v : in) ip.push_back(v.data());
  struct V {
    std::string name;
    runtime::Module m;
    std::vector<std::vector<float>> out;
    std::vector<void*> op;
    double best = 1e300;
  };
  std::vector<V> vs;
  for (int a = 3; a < argc; ++a) {
    if (std::strcmp(argv[a], "-") == 0) unsetenv("POLYC_AB");
    else setenv("POLYC_AB", argv[a], 1);
    codegen::Options o;
    if (const char* dir = std::getenv("AB_ASM"))
      std::ofstream(std::string(dir) + "/v" + std::to_string(a - 2) + ".s")
          << codegen::emit(one, o, codegen::EmitKind::assembly);
    runtime::Module mod;
    if (std::getenv("AB_SO")) {
      std::string so = "/tmp/bench_ab_" + std::to_string(a) + ".so";
      codegen::compile_shared_object(one, o, so);
      mod = runtime::Module::open(so);
    } else {
      mod = codegen::compile_jit(one, o);
    }
    vs.push_back({argv[a], std::move(mod), {}, {}});
    vs.back().out.assign(9, std::vector<float>(n));
    for (auto& v : vs.back().out) vs.back().op.push_back(v.data());
  }
  unsetenv("POLYC_AB");
  double peak = fma_per_ns_ymm();
  for (int r = 0; r < rounds; ++r)
    for (V& v : vs) {
      const polyc_path& p = v.m.paths()[0];
      double t = best_cpu(3, [&] {
        for (int k = 0; k < 8; ++k) p.eval(ip.data(), v.op.data(), n, p.table);
      });
      v.best = std::min(v.best, t);
    }
  const polyc_kernel& k = vs[0].m.kernel_of(vs[0].m.paths()[0]);
  double limit = (k.num_inputs + k.num_monomials + k.num_terms) / 8.0 / peak;
  std::printf("degree %d, peak %.2f ymm FMA/ns, FMA limit %.2f ns/ray\n", degree, peak, limit);
  for (V& v : vs) {
    double ns = v.best * 1e9 / (8.0 * n);
    bool same = true;
    for (std::size_t o = 0; o < 9; ++o)
      same = same && std::memcmp(v.out[o].data(), vs[0].out[o].data(), n * sizeof(float)) == 0;
    std::printf("%-24s %8.2f ns/ray  %.3fx limit  %.3f vs first %s\n", v.name.c_str(), ns, ns / limit,
                ns / (vs[0].best * 1e9 / (8.0 * n)), same ? "" : "(bits differ)");
  }
}
