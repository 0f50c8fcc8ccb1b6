// Evaluation throughput of compiled paths: rays per second per core for the JIT (both code
// shapes, float and double, 256- and 512-bit vectors), the interpreted reference and the C
// "source path" (clang-15 / gcc), with FLOPs per ray and the fraction of the measured FMA peak.
//   bench_eval [--quick] [--features +avx2,-avx512f] [--section ghost|family|image|lens]
//              [--accumulators N] [--emit-asm DIR]
// prints Markdown tables (docs/BENCHMARKS.md, codegen section) for the host CPU with the given
// LLVM feature changes (the C rows get the same changes as -m/-mno- flags); 512-bit rows only
// where the target has AVX-512. --emit-asm writes the assembly of the measured kernels.
#include "bench_codegen_support.h"
#include "compiler/codegen/c_source.h"
#include "compiler/codegen/codegen.h"
#include "compiler/poly/poly_system.h"
#include "synthetic_systems.h"

#include "compiler/driver/driver.h"
#include "frontend/load.h"

#include <dlfcn.h>

#include <cstring>
#include <fstream>
#include <functional>
#include <optional>
#include <vector>

using namespace polyc;
using namespace polyc::bench;

namespace {

constexpr std::size_t kBatch = 1024; // rays per call: inputs and outputs stay in L1

// What the command line chose: every JIT row is compiled with these features, every C row with
// the same as compiler flags.
struct Config {
  std::string features;      // LLVM's "+avx2,-avx512f" on top of the host's
  std::string asm_dir;       // where --emit-asm writes the kernels' assembly (empty: nowhere)
  unsigned accumulators = 0; // --accumulators: partial sums per output (0: the code generator's)
  bool zmm = false;          // the target has 512-bit vectors (AVX-512F after the feature changes)
};
Config config;

codegen::Options options() {
  codegen::Options o;
  o.features = config.features;
  o.accumulators = config.accumulators;
  return o;
}

// "+avx2,-avx512f" as gcc/clang flags: "-mavx2 -mno-avx512f".
std::string compiler_feature_flags(const std::string& features) {
  std::string flags;
  std::size_t pos = 0;
  while (pos < features.size()) {
    std::size_t end = std::min(features.find(',', pos), features.size());
    std::string f = features.substr(pos, end - pos);
    if (f.size() > 1 && (f[0] == '+' || f[0] == '-')) flags += (f[0] == '+' ? " -m" : " -mno-") + f.substr(1);
    pos = end + 1;
  }
  return flags;
}

void emit_asm(std::span<const poly::PolySystem> systems, const codegen::Options& o, const std::string& name) {
  if (config.asm_dir.empty()) return;
  std::ofstream(config.asm_dir + "/" + name + ".s") << codegen::emit(systems, o, codegen::EmitKind::assembly);
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model, family, number;
  auto value = [&] { return line.substr(line.find(':') + 2); };
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0 && model.empty()) model = value();
    else if (line.rfind("cpu family", 0) == 0 && family.empty()) family = value();
    else if (line.rfind("model\t", 0) == 0 && number.empty()) number = value();
  }
  return model + " (family " + family + ", model " + number + ")";
}

struct Buffers {
  std::vector<std::vector<float>> in_f, out_f;
  std::vector<std::vector<double>> in_d, out_d;
  std::vector<const void*> in;
  std::vector<void*> out;
  Buffers(const poly::PolySystem& s, bool f64) {
    auto rays = testing::random_rays(s, kBatch, 5);
    for (auto& r : rays) {
      in_d.emplace_back(r);
      in_f.emplace_back(r.begin(), r.end());
    }
    out_f.assign(s.outputs.size(), std::vector<float>(kBatch));
    out_d.assign(s.outputs.size(), std::vector<double>(kBatch));
    for (std::size_t v = 0; v < rays.size(); ++v)
      in.push_back(f64 ? static_cast<const void*>(in_d[v].data()) : in_f[v].data());
    for (std::size_t o = 0; o < s.outputs.size(); ++o)
      out.push_back(f64 ? static_cast<void*>(out_d[o].data()) : out_f[o].data());
  }
};

struct Peak {
  double ymm = 0, zmm = 0; // FMA instructions per ns
};

// A kernel's time per ray and the FMA peak measured between its runs: the clock of a shared or
// turbo machine drifts, and a peak measured minutes before can put a row above 100 %.
struct Timing {
  double ns = 0;
  Peak peak;
  // Vector FMAs per ns and float FLOPs per ns of the registers `float_lanes` wide.
  double rate(unsigned float_lanes) const { return float_lanes >= 16 ? peak.zmm : peak.ymm; }
  double gflops(unsigned float_lanes) const { return float_lanes >= 16 ? peak.zmm * 32 : peak.ymm * 16; }
};

// fns on one core, round robin: best of 41 CPU-time runs of ~2 ms each (the machine is shared;
// the best run is the one least disturbed: runs shorter than the scheduler's time slice of the
// other engineers' processes, which refill L1 and the op cache after each switch), each round
// followed by a peak sample of ~0.5 ms, the best of which is every fn's peak. Round robin, so
// that a disturbed stretch of time is not taken for a difference between the fns.
std::vector<Timing> time_round_robin(const std::vector<std::function<void()>>& fns) {
  std::vector<int> reps(fns.size(), 1);
  for (std::size_t f = 0; f < fns.size(); ++f)
    for (double t = 0; t < 0.002; reps[f] *= 2) {
      double t0 = thread_cpu_s();
      for (int r = 0; r < reps[f]; ++r) fns[f]();
      t = thread_cpu_s() - t0;
      if (t >= 0.002) break;
    }
  constexpr long kPeakIterations = 250'000; // 3 M multiply-adds
  std::vector<double> best(fns.size(), 1e300);
  Peak peak;
  for (int run = 0; run < 41; ++run) {
    for (std::size_t f = 0; f < fns.size(); ++f) {
      double t0 = thread_cpu_s();
      for (int r = 0; r < reps[f]; ++r) fns[f]();
      best[f] = std::min(best[f], thread_cpu_s() - t0);
    }
    peak.ymm = std::max(peak.ymm, fma_per_ns_ymm(kPeakIterations, 1));
    if (config.zmm) peak.zmm = std::max(peak.zmm, fma_per_ns_zmm(kPeakIterations, 1));
  }
  std::vector<Timing> timings;
  for (std::size_t f = 0; f < fns.size(); ++f)
    timings.push_back({best[f] * 1e9 / (static_cast<double>(reps[f]) * kBatch), peak});
  return timings;
}

template <class F> Timing time_per_ray(F&& fn) { return time_round_robin({std::function<void()>(fn)})[0]; }

// Operations of a kernel that walks Horner tries, from its plan line ("Horner: 1335 operations"),
// or 0 when it walks the monomial tree.
double horner_operations(const std::vector<poly::PolySystem>& systems, const codegen::Options& o) {
  const std::string plan = codegen::describe_plan(systems, o);
  const std::size_t at = plan.find("Horner: ");
  return at == std::string::npos ? 0 : std::strtod(plan.c_str() + at + 8, nullptr);
}

// Vector operations on the FMA pipes per ray: normalization, products, multiply-adds (or, Horner,
// a multiply-add per node).
double fma_ops_per_ray(const polyc_kernel& k, unsigned lanes, double horner = 0) {
  // flops = 2 n_in + products + 2 terms (+ combining adds): products count once, the rest twice.
  double ops = k.num_inputs + (horner > 0 ? horner : k.num_monomials + k.num_terms);
  return ops / lanes;
}

// `bits`: vector register width used (0: unknown, scalar or compiler-chosen).
// `limit_ops`: vector operations per ray on the FMA pipes, timed at the row's own peak.
void row(const char* variant, unsigned lanes, unsigned bits, const Timing& t, double flops, double limit_ops) {
  const double ns = t.ns, limit_ns = limit_ops / t.rate(bits / 32);
  double peak_gflops = t.gflops(bits / 32); // float FLOP/ns
  if (std::strstr(variant, "double")) peak_gflops /= 2;
  double gflops = flops / ns;
  std::string l = lanes ? std::to_string(lanes) + " × " + std::to_string(bits) + " bit" : "compiler";
  std::printf("| %s | %s | %.2f | %.1f | %.0f | %.1f | %.0f %% | %.2f | %.2f× |\n", variant, l.c_str(), ns, 1e3 / ns,
              flops, gflops, 100 * gflops / peak_gflops, limit_ns, ns / limit_ns);
  std::fflush(stdout);
}

struct CModule {
  void* handle = nullptr;
  const polyc_kernel_fn* kernels = nullptr;
  const void* const* tables = nullptr;
  const unsigned* path_kernel = nullptr;
};

CModule load_c(const std::string& so) {
  CModule m;
  m.handle = dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!m.handle) return m;
  m.kernels = static_cast<const polyc_kernel_fn*>(dlsym(m.handle, "polyc_c_kernels"));
  m.tables = static_cast<const void* const*>(dlsym(m.handle, "polyc_c_tables"));
  m.path_kernel = static_cast<const unsigned*>(dlsym(m.handle, "polyc_c_path_kernel"));
  return m;
}

void ghost_table(bool quick) {
  std::vector<poly::PolySystem> one = testing::ghost_family(1, {5, 3, 9}, 2012);
  const poly::PolySystem& s = one[0];
  std::printf("\n### One ghost: degree 3, 5 inputs, 9 outputs, %d terms\n\n", s.total_terms());
  std::printf(
      "FMA-limit: the vector operations per ray (normalization, products, multiply-adds) at the measured FMA rate; double rows against the double peak.\n\n");
  std::printf(
      "| variant | lanes | ns/ray | Mrays/s/core | FLOPs/ray | GFLOP/s | of FMA peak | FMA-limit ns/ray | ratio |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");

  double ops8 = 0, flops_ref = 0; // the 8-lane float JIT kernel's, which the C rows compile too
  struct Jit {
    const char* name;
    codegen::Precision p;
    codegen::CodeShape shape;
    unsigned w;
  };
  const Jit jits[] = {
      {"JIT tables float", codegen::Precision::f32, codegen::CodeShape::shared_tables, 8},
      {"JIT tables float", codegen::Precision::f32, codegen::CodeShape::shared_tables, 16},
      {"JIT constants float", codegen::Precision::f32, codegen::CodeShape::folded_constants, 8},
      {"JIT constants float", codegen::Precision::f32, codegen::CodeShape::folded_constants, 16},
      {"JIT tables double", codegen::Precision::f64, codegen::CodeShape::shared_tables, 4},
      {"JIT tables double", codegen::Precision::f64, codegen::CodeShape::shared_tables, 8},
  };
  bool skipped = false;
  for (const Jit& j : jits) {
    if (j.w * (j.p == codegen::Precision::f64 ? 64 : 32) >= 512 && !config.zmm) {
      skipped = true;
      continue;
    }
    codegen::Options o = options();
    o.precision = j.p;
    o.shape = j.shape;
    o.vector_width = j.w;
    runtime::Module m = codegen::compile_jit(one, o);
    emit_asm(one, o,
             std::string("ghost_") + (j.shape == codegen::CodeShape::folded_constants ? "constants_" : "tables_") +
                 (j.p == codegen::Precision::f64 ? "double_" : "float_") + std::to_string(j.w));
    const polyc_path& path = m.paths()[0];
    const polyc_kernel& k = m.kernel_of(path);
    bool f64 = j.p == codegen::Precision::f64;
    Buffers b(s, f64);
    Timing t = time_per_ray([&] { path.eval(b.in.data(), b.out.data(), kBatch, path.table); });
    unsigned float_lanes = f64 ? j.w * 2 : j.w; // register width in float lanes
    if (!f64 && j.w == 8 && j.shape == codegen::CodeShape::shared_tables)
      ops8 = fma_ops_per_ray(k, j.w), flops_ref = path.flops_per_ray;
    row(j.name, j.w, float_lanes * 32, t, path.flops_per_ray, fma_ops_per_ray(k, j.w));
  }

  // Interpreted reference: poly::evaluate per ray (double).
  {
    Buffers b(s, true);
    std::vector<double> p(5), out(9);
    Timing t = time_per_ray([&] {
      for (std::size_t r = 0; r < kBatch; ++r) {
        for (int v = 0; v < 5; ++v) p[v] = b.in_d[v][r];
        poly::evaluate(s, p.data(), out.data());
        b.out_d[0][r] = out[0];
      }
    });
    row("interpreted (poly::evaluate, double)", 1, 64, t, flops_ref, ops8);
  }

  // The source path: the same kernels as C, compiled by clang-15 and gcc.
  struct Cc {
    const char* compiler;
    const char* flags;
    codegen::CodeShape shape;
  };
  if (skipped) std::printf("| 512-bit rows | skipped: the target has no AVX-512 |||||||\n");
  std::vector<Cc> ccs = {{"clang-15", "-O2 -march=native", codegen::CodeShape::shared_tables},
                         {"clang-15", "-O3 -march=native", codegen::CodeShape::shared_tables},
                         {"gcc", "-O2 -march=native", codegen::CodeShape::shared_tables},
                         {"gcc", "-O3 -march=native", codegen::CodeShape::shared_tables},
                         {"clang-15", "-O2 -march=native", codegen::CodeShape::folded_constants},
                         {"gcc", "-O2 -march=native", codegen::CodeShape::folded_constants}};
  if (quick) ccs.resize(1);
  for (const Cc& cc : ccs) {
    if (!have_program(cc.compiler)) continue;
    codegen::Options o = options();
    o.shape = cc.shape;
    std::string src = codegen::c_source(one, o);
    std::string stem = std::string("eval_") + cc.compiler +
                       (cc.shape == codegen::CodeShape::folded_constants ? "_k" : "_t") + cc.flags[2];
    const std::string flags = cc.flags + compiler_feature_flags(config.features);
    SourceCompile sc = compile_c(src, cc.compiler, flags, stem);
    if (!sc.ok) continue;
    CModule cm = load_c(sc.so);
    if (!cm.kernels) continue;
    Buffers b(s, false);
    polyc_kernel_fn fn = cm.kernels[cm.path_kernel[0]];
    const void* table = cm.tables[0];
    Timing t = time_per_ray([&] { fn(b.in.data(), b.out.data(), kBatch, table); });
    std::string name = std::string("C ") + (cc.shape == codegen::CodeShape::folded_constants ? "constants" : "tables") +
                       " float, " + cc.compiler + " " + flags;
    row(name.c_str(), 0, 256, t, flops_ref, ops8);
    dlclose(cm.handle);
  }
}

// Many ghosts on the same batch of rays: path after path through eval, and all at once through
// eval_paths (monomials once per ray, then the coefficient tables times the monomial vector).
void family_table() {
  auto ghosts = testing::ghost_family(861, {5, 3, 9}, 42);
  std::printf("\n### All 861 ghosts (degree 3) on the same rays, table-driven, float\n\n");
  std::printf(
      "| lanes | entry | block monomials | ns per ray per path | Mrays·paths/s/core | FLOPs/ray/path | of FMA peak |\n|---|---|---|---|---|---|---|\n");
  for (unsigned w : {8u, 16u}) {
    if (w >= 16 && !config.zmm) {
      std::printf("| 16 | skipped: the target has no AVX-512 ||||||\n");
      continue;
    }
    for (unsigned block : {0u, 16u, 24u, 64u}) {
      codegen::Options o = options();
      o.vector_width = w;
      o.block_monomials = block ? block : 16;
      runtime::Module m = codegen::compile_jit(ghosts, o);
      Buffers b(ghosts[0], false);
      std::vector<std::uint32_t> all;
      for (std::uint32_t p = 0; p < m.paths().size(); ++p) all.push_back(p);
      // Every path writes into the same 9 output arrays (the bench only times them).
      std::vector<void*> outs;
      for (std::size_t p = 0; p < all.size(); ++p) outs.insert(outs.end(), b.out.begin(), b.out.end());
      Timing t;
      if (block == 0)
        t = time_per_ray([&] {
          for (const polyc_path& p : m.paths()) p.eval(b.in.data(), b.out.data(), kBatch, p.table);
        });
      else t = time_per_ray([&] { m.eval_paths(all, b.in.data(), outs.data(), kBatch); });
      const double ns = t.ns / static_cast<double>(m.paths().size());
      // Per path, eval_paths spends only the multiply-adds; the products are shared.
      const polyc_kernel& k = m.kernel_of(m.paths()[0]);
      double flops = block == 0 ? m.paths()[0].flops_per_ray : 2.0 * k.num_terms;
      std::printf("| %u | %s | %s | %.2f | %.1f | %.0f | %.0f %% |\n", w, block ? "eval_paths" : "eval, path by path",
                  block ? std::to_string(block).c_str() : "–", ns, 1e3 / ns, flops, 100 * flops / ns / t.gflops(w));
      std::fflush(stdout);
      if (block == 64) {
        // The same module with the 9 output arrays moved to 8 offsets mod 4 KiB (each 16 KiB
        // apart), timed round robin: one offset after the other, a disturbed stretch of the run
        // read as a slow layout (3.3-5.5 ns over the offsets on Zen 3; round robin 3.66-3.80).
        std::vector<float> arena(9 * 4096 + 1024 + kBatch);
        const auto page = (reinterpret_cast<std::uintptr_t>(arena.data()) + 4095) & ~std::uintptr_t{4095};
        std::vector<std::vector<void*>> layouts;
        for (std::size_t off = 0; off < 4096; off += 512) {
          layouts.emplace_back();
          for (std::size_t p = 0; p < all.size(); ++p)
            for (int o = 0; o < 9; ++o) layouts.back().push_back(reinterpret_cast<float*>(page + off) + o * 4096);
        }
        std::vector<std::function<void()>> fns;
        for (const std::vector<void*>& moved : layouts)
          fns.push_back([&] { m.eval_paths(all, b.in.data(), moved.data(), kBatch); });
        double lo = 1e300, hi = 0, pct_lo = 1e300, pct_hi = 0;
        for (const Timing& at : time_round_robin(fns)) {
          const double ns_at = at.ns / static_cast<double>(m.paths().size()), pct = 100 * flops / ns_at / at.gflops(w);
          lo = std::min(lo, ns_at), hi = std::max(hi, ns_at);
          pct_lo = std::min(pct_lo, pct), pct_hi = std::max(pct_hi, pct);
        }
        std::printf("| %u | eval_paths, outputs at 8 offsets mod 4 KiB | %u | %.2f–%.2f | | %.0f | %.0f–%.0f %% |\n", w,
                    block, lo, hi, flops, pct_lo, pct_hi);
        std::fflush(stdout);
      }
    }
  }
}

// Image paths of higher degree (6 inputs with zoom), one system each.
void image_table() {
  std::printf("\n### Image paths (6 inputs, 9 outputs), float, JIT tables vs interpreted\n\n");
  std::printf(
      "Products count 1 FLOP and multiply-adds 2, so even the FMA limit (every vector operation at the measured FMA rate) is below 100 %% of the FLOP peak: its column says how far.\n\n");
  std::printf(
      "The walk: the shared monomial tree (its monomials) or Horner tries (their operations, each FLOP count the kernel's own); where the default is Horner the monomial walk of the same path is timed beside it, and the C rows compile the default walk.\n\n");
  std::printf(
      "| degree | terms | walk | FLOPs/ray | JIT lanes | JIT ns/ray | of FMA peak | FMA-limit ns/ray (of FMA peak) | ratio | interpreted ns/ray | speed-up |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int degree : {3, 5, 7}) {
    std::vector<poly::PolySystem> one{testing::optics_system({6, degree, 9}, 99, "image")};
    codegen::Options o = options();
    runtime::Module m = codegen::compile_jit(one, o);
    emit_asm(one, o, "image_degree" + std::to_string(degree));
    const polyc_path& path = m.paths()[0];
    Buffers b(one[0], false);
    // Where the default walk is Horner, the monomial walk of the same path beside it, timed round
    // robin with it: the same polynomial in fewer operations, and the FLOPs of both.
    const double horner = horner_operations(one, o);
    codegen::Options mono = o;
    mono.walk = codegen::WalkChoice::monomials;
    std::optional<runtime::Module> m_mono;
    if (horner > 0) m_mono.emplace(codegen::compile_jit(one, mono));
    std::vector<std::function<void()>> fns{[&] { path.eval(b.in.data(), b.out.data(), kBatch, path.table); }};
    if (m_mono) {
      const polyc_path& q = m_mono->paths()[0];
      fns.push_back([&] { q.eval(b.in.data(), b.out.data(), kBatch, q.table); });
    }
    const std::vector<Timing> timed = time_round_robin(fns);
    const Timing t = timed[0];
    const double ns = t.ns;
    std::vector<double> p(6), out(9);
    double ns_ref = time_per_ray([&] {
                      for (std::size_t r = 0; r < kBatch; r += 8) {
                        for (int v = 0; v < 6; ++v) p[v] = b.in_d[v][r];
                        poly::evaluate(one[0], p.data(), out.data());
                        b.out_d[0][r] = out[0];
                      }
                    }).ns *
                    8;
    unsigned lanes = m.info().vector_width;
    const double peak_gflops = t.gflops(lanes);
    // The FMA limit as in the ghost table: normalization, products and multiply-adds at the FMA rate.
    const double ops = fma_ops_per_ray(m.kernel_of(path), lanes, horner), limit = ops / t.rate(lanes);
    const std::string walk = horner > 0 ? "Horner, " + std::to_string(static_cast<int>(horner)) + " operations"
                                        : "monomials, " + std::to_string(m.kernel_of(path).num_monomials);
    std::printf("| %d | %d | %s | %u | %u | %.2f | %.0f %% | %.2f (%.0f %%) | %.2f× | %.0f | %.0f× |\n", degree,
                one[0].total_terms(), walk.c_str(), path.flops_per_ray, lanes, ns,
                100 * path.flops_per_ray / ns / peak_gflops, limit, 100 * path.flops_per_ray / limit / peak_gflops,
                ns / limit, ns_ref, ns_ref / ns);
    if (m_mono) {
      const polyc_path& q = m_mono->paths()[0];
      const Timing& tm = timed[1];
      const double ops_m = fma_ops_per_ray(m_mono->kernel_of(q), lanes), limit_m = ops_m / tm.rate(lanes);
      std::printf("| %d | the monomial walk (%u monomials), same run | | %u | %u | %.2f | %.0f %% | %.2f (%.0f %%) | "
                  "%.2f× | | Horner %.2f× faster; in these FLOPs Horner at %.0f %% |\n",
                  degree, m_mono->kernel_of(q).num_monomials, q.flops_per_ray, lanes, tm.ns,
                  100 * q.flops_per_ray / tm.ns / tm.gflops(lanes), limit_m,
                  100 * q.flops_per_ray / limit_m / tm.gflops(lanes), tm.ns / limit_m, tm.ns / ns,
                  100 * q.flops_per_ray / ns / peak_gflops);
    }
    std::fflush(stdout);
    // The same kernel as C (the source path), for what the C compilers make of it on this target.
    if (degree <= 5)
      for (const char* cc : {"gcc", "clang-15"}) {
        if (!have_program(cc)) continue;
        const std::string flags = "-O3 -march=native" + compiler_feature_flags(config.features);
        codegen::Options same = o;
        same.walk = horner > 0 ? codegen::WalkChoice::horner : codegen::WalkChoice::monomials;
        SourceCompile sc = compile_c(codegen::c_source(one, same), cc, flags,
                                     "image" + std::to_string(degree) + "_" + cc);
        if (!sc.ok) continue;
        CModule cm = load_c(sc.so);
        if (!cm.kernels) continue;
        polyc_kernel_fn fn = cm.kernels[cm.path_kernel[0]];
        const void* table = cm.tables[0];
        const Timing c = time_per_ray([&] { fn(b.in.data(), b.out.data(), kBatch, table); });
        std::printf("| %d | C tables, %s %s | | | | %.2f | %.0f %% | | %.2f× | | JIT %.2f× faster |\n", degree, cc,
                    flags.c_str(), c.ns, 100 * path.flops_per_ray / c.ns / c.gflops(lanes),
                    c.ns / (ops / c.rate(lanes)), c.ns / ns);
        std::fflush(stdout);
        dlclose(cm.handle);
      }
  }
}

// Bundled lenses through the paths stage: the image path and ghosts, JIT (float, tables) vs the
// interpreted polynomial vs the exact tracer of the same path (compiler/optics via paths).
void lens_table() {
  std::printf("\n### Bundled lenses, degree 3, wavelength varying (paths stage systems)\n\n");
  std::printf(
      "| lens | path | terms | FLOPs/ray | JIT ns/ray | of FMA peak | interpreted ns/ray | exact tracer ns/ray | JIT vs exact |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const char* name : {"brendel-tessar", "double-gauss", "canon-anamorphic-42"}) {
    try {
      driver::Options po;
      po.scene.degree = 3;
      po.scene.vary_wavelength = true;
      const driver::Compilation model = driver::compile(
          frontend::load_lens(std::string(POLYC_SOURCE_DIR) + "/lenses/" + name + ".lens"), po);
      codegen::Options o = options();
      runtime::Module m = codegen::compile_jit(model.systems, o);
      // The image path, the first ghost and one from the middle.
      std::vector<std::size_t> picks{0, 1, model.systems.size() / 2};
      for (std::size_t p : picks) {
        if (p >= model.systems.size()) continue;
        const poly::PolySystem& s = model.systems[p];
        const polyc_path& path = m.paths()[p];
        Buffers b(s, false);
        const Timing t = time_per_ray([&] { path.eval(b.in.data(), b.out.data(), kBatch, path.table); });
        const double ns = t.ns;
        std::vector<double> phys(s.inputs.size()), out(s.outputs.size());
        double interp = time_per_ray([&] {
                          for (std::size_t r = 0; r < kBatch; r += 4) {
                            for (std::size_t v = 0; v < phys.size(); ++v) phys[v] = b.in_d[v][r];
                            poly::evaluate(s, phys.data(), out.data());
                          }
                        }).ns *
                        4;
        double exact = time_per_ray([&] {
                         for (std::size_t r = 0; r < kBatch; r += 16) {
                           for (std::size_t v = 0; v < phys.size(); ++v) phys[v] = b.in_d[v][r];
                           volatile auto e =
                               paths::exact_outputs(model.paths[p], model.setup, phys.data()).values.size();
                           (void)e;
                         }
                       }).ns *
                       16;
        unsigned lanes = m.info().vector_width;
        std::printf("| %s | %s | %d | %u | %.2f | %.0f %% | %.0f | %.0f | %.0f× |\n", name, s.name.c_str(),
                    s.total_terms(), path.flops_per_ray, ns, 100 * path.flops_per_ray / ns / t.gflops(lanes), interp,
                    exact, exact / ns);
        std::fflush(stdout);
      }
    } catch (const std::exception& e) {
      std::printf("| %s | failed: %s |\n", name, e.what());
    }
  }
}

} // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string section;
  for (int a = 1; a < argc; ++a) {
    std::string arg = argv[a];
    auto value = [&]() -> std::string {
      if (a + 1 >= argc) {
        std::fprintf(stderr, "bench_eval: %s needs a value\n", arg.c_str());
        std::exit(2);
      }
      return argv[++a];
    };
    if (arg == "--quick") quick = true;
    else if (arg == "--features") config.features = value();
    else if (arg == "--emit-asm") config.asm_dir = value();
    else if (arg == "--section") section = value();
    else if (arg == "--accumulators") config.accumulators = static_cast<unsigned>(std::atoi(value().c_str()));
    else {
      std::fprintf(stderr,
                   "bench_eval: unknown argument '%s'\nusage: bench_eval [--quick] [--features +avx2,-avx512f] "
                   "[--section ghost|family|image|lens] [--accumulators N] [--emit-asm DIR]\n",
                   arg.c_str());
      return 2;
    }
  }
  if (section != "" && section != "ghost" && section != "family" && section != "image" && section != "lens") {
    std::fprintf(stderr, "bench_eval: --section is one of ghost, family, image, lens (got '%s')\n", section.c_str());
    return 2;
  }
  std::string target;
  try {
    target = codegen::describe_target(options());
    config.zmm = codegen::resolve_vector_width(options()) >= 16;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_eval: --features '%s': %s\n", config.features.c_str(), e.what());
    return 2;
  }
  // The zmm loop runs only where the host has AVX-512 and the features keep it.
  Peak peak{fma_per_ns_ymm(), config.zmm ? fma_per_ns_zmm() : 0.0};
  std::printf("CPU: %s\n", cpu_model().c_str());
  std::printf("target: %s, %u vector registers; features changed by --features: %s\n",
              target.substr(0, target.find(' ')).c_str(), codegen::vector_registers(options()),
              config.features.empty() ? "none" : config.features.c_str());
  std::printf("LLVM features: %s\n", target.substr(target.find(' ') + 1).c_str());
  if (config.zmm)
    std::printf("FMA peak of one core: %.2f ymm FMA/ns (%.1f float GFLOP/s), %.2f zmm FMA/ns (%.1f float GFLOP/s)\n",
                peak.ymm, peak.ymm * 16, peak.zmm, peak.zmm * 32);
  else
    std::printf("FMA peak of one core: %.2f ymm FMA/ns (%.1f float GFLOP/s); no AVX-512 on this target: 512-bit rows "
                "skipped\n",
                peak.ymm, peak.ymm * 16);
  std::printf("Every row's percentage and ratio use the peak measured between that row's own runs (the best of 41 "
              "samples of 3 M multiply-adds).\n");
  if (section.empty() || section == "ghost") ghost_table(quick);
  if (!quick) {
    if (section.empty() || section == "family") family_table();
    if (section.empty() || section == "image") image_table();
    if (section.empty() || section == "lens") lens_table();
  }
  return 0;
}
