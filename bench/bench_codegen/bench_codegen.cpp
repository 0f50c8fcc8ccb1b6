// Compile time, stage by stage, from PolySystems to callable code: the shared-structure shape
// (kernels + coefficient tables) and the per-path shape (constants folded), against the source
// path this design avoids (the same kernels as C, compiled by clang-15 and gcc).
//   bench_codegen [--degrees 1,3,5,7] [--lenses A.lens,B.lens] [--no-lenses] [--sweep] [--no-source]
// Real lenses go through the paths stage (compiler/paths) when it is linked; the synthetic
// 861-ghost family (degree 3, 5 inputs, 9 outputs) always runs. Prints Markdown tables.
#include "bench_codegen_support.h"
#include "compiler/codegen/c_source.h"
#include "compiler/codegen/codegen.h"
#include "frontend/text_util.h"
#include "synthetic_systems.h"

#ifdef POLYC_HAVE_PATHS
#include "compiler/driver/driver.h"
#include "frontend/load.h"
#endif

#include <cstring>
#include <vector>

using namespace polyc;
using namespace polyc::bench;

namespace {

struct Args {
  std::vector<int> degrees{1, 3, 5, 7};
  std::vector<std::string> lenses{"brendel-tessar", "double-gauss", "canon-anamorphic-42"};
  bool lens_runs = true, sweep = false, source = true;
  double folded_budget_terms = 40000; // constants shape beyond this is measured on a subset
};

struct Measured {
  codegen::CompileReport report;
  double wall = 0;
  double scale = 1; // extrapolation factor when a subset was compiled
};

Measured jit(const std::vector<poly::PolySystem>& systems, const codegen::Options& o, double* eval_ns = nullptr) {
  Measured m;
  double w0 = wall_s();
  runtime::Module module = codegen::compile_jit(systems, o, &m.report);
  m.wall = wall_s() - w0;
  if (eval_ns) { // ns per ray of the first path, 1024-ray batches, float
    const polyc_path& p = module.paths()[0];
    auto rays = testing::random_rays(systems[0], 1024, 1);
    std::vector<std::vector<float>> in, out(p.num_outputs, std::vector<float>(1024));
    std::vector<const void*> ip;
    std::vector<void*> op;
    for (auto& r : rays) in.emplace_back(r.begin(), r.end());
    for (auto& v : in) ip.push_back(v.data());
    for (auto& v : out) op.push_back(v.data());
    *eval_ns = best_cpu(
                   5,
                   [&] {
      for (int r = 0; r < 500; ++r) p.eval(ip.data(), op.data(), 1024, p.table);
                   }) *
        1e9 / (500.0 * 1024);
  }
  return m;
}

double cpu_sum(const codegen::StageTimes& t) { return t.plan + t.ir_build + t.optimization + t.machine_code + t.link; }

std::string stages(const Measured& m) {
  const auto& t = m.report.times;
  char buf[200];
  std::snprintf(buf, sizeof buf, "%.0f / %.0f / %.0f / %.0f / %.0f", 1e3 * t.plan * m.scale, 1e3 * t.ir_build * m.scale,
                1e3 * t.optimization * m.scale, 1e3 * t.machine_code * m.scale, 1e3 * t.link * m.scale);
  return buf;
}

// The first paths whose terms fit the budget (the constants shape costs ~ one function per path).
std::vector<poly::PolySystem> subset(const std::vector<poly::PolySystem>& all, double budget, double& scale) {
  std::vector<poly::PolySystem> out;
  long terms = 0, total = 0;
  for (const auto& s : all) total += s.total_terms();
  for (const auto& s : all) {
    if (terms > budget && !out.empty()) break;
    out.push_back(s);
    terms += s.total_terms();
  }
  scale = static_cast<double>(total) / static_cast<double>(std::max(1L, terms));
  return out;
}

void header() {
  std::printf(
      "| case | degree | paths | terms | kernels | pattern terms | tables: plan / IR / opt / MC / link CPU ms | tables wall ms | "
      "constants: plan / IR / opt / MC / link CPU ms | constants wall ms | C tables clang-15 -O2 s | C constants gcc -O2 s | C constants / IR tables |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
}

void run_case(const std::string& name, int degree, const std::vector<poly::PolySystem>& systems, const Args& args,
              double paths_ms) {
  long terms = 0;
  for (const auto& s : systems) terms += s.total_terms();
  codegen::Options tables;
  Measured t = jit(systems, tables);

  codegen::Options folded;
  folded.shape = codegen::CodeShape::folded_constants;
  double scale = 1;
  auto part = subset(systems, args.folded_budget_terms, scale);
  Measured k = jit(part, folded);
  k.scale = scale;

  std::string c_tables = "–", c_folded = "–", ratio = "–";
  if (args.source) {
    char buf[64];
    if (have_program("clang-15")) {
      SourceCompile sc = compile_c(codegen::c_source(systems, tables), "clang-15", "-O2 -march=native", "ct");
      if (sc.ok) std::snprintf(buf, sizeof buf, "%.2f", sc.cpu_s), c_tables = buf;
    }
    if (have_program("gcc")) {
      SourceCompile sc = compile_c(codegen::c_source(part, folded), "gcc", "-O2 -march=native", "cf");
      if (sc.ok) {
        std::snprintf(buf, sizeof buf, scale > 1.01 ? "%.1f (×%.1f extrapolated)" : "%.2f", sc.cpu_s * scale, scale);
        c_folded = buf;
        std::snprintf(buf, sizeof buf, "%.0f×", sc.cpu_s * scale / cpu_sum(t.report.times));
        ratio = buf;
      }
    }
  }
  char kwall[64];
  std::snprintf(kwall, sizeof kwall, scale > 1.01 ? "%.0f (×%.1f extrapolated)" : "%.0f", 1e3 * k.wall * scale, scale);
  std::printf("| %s%s | %d | %zu | %ld | %zu | %zu | %s | %.0f | %s | %s | %s | %s | %s |\n", name.c_str(),
              paths_ms > 0 ? (" (paths stage " + std::to_string(static_cast<int>(paths_ms)) + " ms)").c_str() : "",
              degree, systems.size(), terms, t.report.kernels, t.report.pattern_terms, stages(t).c_str(), 1e3 * t.wall,
              stages(k).c_str(), kwall, c_tables.c_str(), c_folded.c_str(), ratio.c_str());
  std::fflush(stdout);
}

// -O levels, instruction selectors and threads on one case, both shapes.
void sweep(const std::vector<poly::PolySystem>& systems, const std::string& name) {
  std::printf("\n### Code generator options on %s (%zu paths)\n\n", name.c_str(), systems.size());
  std::printf(
      "| shape | -O | IR passes | ISel | threads | kernels | IR instructions | IR build ms | opt ms | MC ms | link ms | wall ms | eval ns/ray |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  double scale = 1;
  auto part = subset(systems, 15000, scale);
  for (auto shape : {codegen::CodeShape::shared_tables, codegen::CodeShape::folded_constants}) {
    const auto& input = shape == codegen::CodeShape::shared_tables ? systems : part;
    struct Variant {
      int o, ir;
      bool fast;
      unsigned threads;
    };
    const Variant variants[] = {{0, 0, false, 2}, {0, 0, true, 2},  {1, 0, false, 2},
                                {1, 1, false, 2}, {2, 0, false, 2}, {2, 2, false, 2},
                                {2, 2, false, 1}, {3, 3, false, 2}, {2, 0, true, 2}};
    for (const Variant& v : variants) {
      codegen::Options o;
      o.shape = shape;
      o.opt_level = v.o;
      o.ir_opt_level = v.ir;
      o.fast_isel = v.fast;
      o.threads = v.threads;
      double ns = 0;
      Measured m = jit(input, o, &ns);
      const auto& t = m.report.times;
      std::printf(
          "| %s%s | %d | %s | %s | %u | %zu | %zu | %.0f | %.0f | %.0f | %.0f | %.0f | %.2f |\n",
          shape == codegen::CodeShape::shared_tables ? "tables" : "constants",
          shape == codegen::CodeShape::shared_tables ? "" : (" (" + std::to_string(input.size()) + " paths)").c_str(),
          v.o, v.ir ? ("O" + std::to_string(v.ir)).c_str() : "none", v.fast ? "FastISel" : "SelectionDAG", v.threads,
          m.report.kernels, m.report.ir_instructions, 1e3 * t.ir_build, 1e3 * t.optimization, 1e3 * t.machine_code,
          1e3 * t.link, 1e3 * m.wall, ns);
      std::fflush(stdout);
    }
  }
}

} // namespace

int main(int argc, char** argv) {
  Args args;
  for (int a = 1; a < argc; ++a) {
    std::string s = argv[a];
    if (s == "--degrees" && a + 1 < argc) {
      args.degrees.clear();
      for (const auto& d : frontend::split_list(argv[++a])) args.degrees.push_back(std::stoi(d));
    } else if (s == "--lenses" && a + 1 < argc) {
      args.lenses = frontend::split_list(argv[++a]);
    } else if (s == "--no-lenses") {
      args.lens_runs = false;
    } else if (s == "--sweep") {
      args.sweep = true;
    } else if (s == "--no-source") {
      args.source = false;
    } else {
      std::fprintf(stderr,
                   "usage: bench_codegen [--degrees 1,3,5,7] [--lenses A,B] [--no-lenses] [--sweep] [--no-source]\n");
      return 2;
    }
  }
  std::printf("target: %s, %u float lanes\n\n", codegen::describe_target(codegen::Options{}).substr(0, 40).c_str(),
              codegen::resolve_vector_width(codegen::Options{}));
  {
    // The first compile in a process also pays LLVM's start-up (target registration, option
    // parsing, faulting in libLLVM); the table rows are all warm.
    auto one = testing::ghost_family(1, {4, 2, 4}, 1);
    double w0 = wall_s(), c0 = thread_cpu_s();
    codegen::compile_jit(one, codegen::Options{});
    double cold_wall = wall_s() - w0, cold_cpu = thread_cpu_s() - c0;
    w0 = wall_s(), c0 = thread_cpu_s();
    codegen::compile_jit(one, codegen::Options{});
    std::printf("first compile in the process: %.0f ms wall (%.0f ms CPU on this thread); the next one: "
                "%.0f ms wall (%.0f ms CPU)\n\n",
                1e3 * cold_wall, 1e3 * cold_cpu, 1e3 * (wall_s() - w0), 1e3 * (thread_cpu_s() - c0));
  }
  header();
  auto family = testing::ghost_family(861, {5, 3, 9}, 42);
  run_case("synthetic 861 ghosts, one pattern", 3, family, args, 0);
  auto pruned = testing::ghost_family(861, {5, 3, 9}, 43, 0.3);
  run_case("synthetic 861 ghosts, 30 % pruned", 3, pruned, args, 0);

#ifdef POLYC_HAVE_PATHS
  if (args.lens_runs)
    for (const std::string& lens_name : args.lenses)
      for (int degree : args.degrees) {
        try {
          std::string file = lens_name.find('/') == std::string::npos
                                 ? std::string(POLYC_SOURCE_DIR) + "/lenses/" + lens_name + ".lens"
                                 : lens_name;
          double t0 = wall_s();
          driver::Options po;
          po.scene.degree = degree;
          po.scene.vary_wavelength = true;
          const driver::Compilation model = driver::compile(frontend::load_lens(file), po);
          double paths_ms = 1e3 * (wall_s() - t0);
          run_case(lens_name, degree, model.systems, args, paths_ms);
        } catch (const std::exception& e) {
          std::printf("| %s | %d | failed: %s |\n", lens_name.c_str(), degree, e.what());
        }
      }
#endif
  if (args.sweep) sweep(family, "synthetic 861 ghosts, degree 3");
  return 0;
}
