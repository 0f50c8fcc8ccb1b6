// `polyc compile`: lens (or polynomial CSV) → shared object / object / LLVM IR / assembly, with
// per-stage times (--time-passes), -O levels, precision, code shape and target options.
#include "commands.h"
#include "lens_systems.h"
#include "fit_options.h" // --fit: domain-fitted polynomials, --measure: their accuracy (compiler/fit)

#include "compiler/codegen/codegen.h"
#include "compiler/codegen/derivatives.h"
#include "opencl_compile.h"
#include "compiler/poly/print.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>

namespace polyc::cli {

} // namespace polyc::cli

namespace {
using namespace polyc;

std::vector<std::string> split_list(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream s(list);
  for (std::string item; std::getline(s, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

// A one-line progress bar on stderr for long compiles (only on a terminal).
struct ProgressBar {
  std::mutex mutex;
  bool active = false;
  void update(std::size_t done, std::size_t total) {
    std::lock_guard lock(mutex);
    int width = 30, filled = static_cast<int>(width * done / std::max<std::size_t>(total, 1));
    std::fprintf(stderr, "\rcompiling [%s%s] %zu/%zu modules", std::string(filled, '#').c_str(),
                 std::string(width - filled, ' ').c_str(), done, total);
    if (done == total) std::fprintf(stderr, "\n");
    active = done != total;
  }
};

POLYC_COMMAND("compile", "Compile a lens (or polynomial systems) to a shared object or object code",
              [](CLI::App& sub) {
  struct Args {
    std::string lens, from_poly, output, emit = "so", target = "native", precision = "float",
                shape = "tables", cpu = "native", features, name, linker = "cc", jacobian_of,
                jacobian_wrt;
    int opt = 2, ir_passes = 0, degree = -1, jacobian_order = 0;
    unsigned width = 0, threads = 2, max_ops = 2500;
    double union_slack = 0.25;
    bool header = false, time_passes = false, fast_isel = false, quiet = false;
    std::string max_error;
    int max_error_rays = 256;
    double max_error_domain = 1.0;
  };
  auto a = std::make_shared<Args>();
  sub.add_option("lens", a->lens, "lens file (.lens, .fx, .dat, .zmx)");
  sub.add_option("--from-poly", a->from_poly,
                 "compile polynomial systems from CSV (path,output,<inputs...>,coefficient)")
      ->check(CLI::ExistingFile);
  sub.add_option("-o,--output", a->output, "output file (default: <name>.so / .o / .ll / .s)");
  sub.add_option("--emit", a->emit, "so | obj | llvm | asm")
      ->capture_default_str()
      ->check(CLI::IsMember({"so", "obj", "llvm", "asm"}));
  sub.add_flag("--emit-header", a->header, "also write a C header next to the output (.h)");
  sub.add_option("-O", a->opt, "code generator optimization level 0..3")->capture_default_str()->check(CLI::Range(0, 3));
  sub.add_option("--ir-passes", a->ir_passes,
                 "LLVM IR pass pipeline level 0..3 (0: none; the IR is emitted ready for the code generator)")
      ->capture_default_str()
      ->check(CLI::Range(0, 3));
  sub.add_option("--target", a->target,
                 "native | spir | spirv | opencl-c (OpenCL device code: --emit=so writes the .bc, "
                 ".spv or .cl, --emit=llvm the SPIR module; --vector-width is rays per work-item)")
      ->capture_default_str();
  sub.add_option("--degree", a->degree, "truncation degree (default: the scene's)")->check(CLI::Range(1, 15));
  sub.add_option("--precision", a->precision, "float | double")
      ->capture_default_str()
      ->check(CLI::IsMember({"float", "double"}));
  sub.add_option("--shape", a->shape,
                 "tables: kernels shared by sparsity pattern, coefficient tables as data; "
                 "constants: one function per path with coefficients folded in")
      ->capture_default_str()
      ->check(CLI::IsMember({"tables", "constants"}));
  sub.add_option("--vector-width", a->width, "lanes per vector (default: from the CPU)");
  sub.add_option("--cpu", a->cpu, "target CPU (native: this host)")->capture_default_str();
  sub.add_option("--features", a->features, "target features, e.g. +avx2,-avx512f");
  sub.add_flag("--fast-isel", a->fast_isel, "FastISel instead of SelectionDAG");
  sub.add_option("--threads,-j", a->threads, "modules compiled in parallel")->capture_default_str();
  sub.add_option("--max-function-ops", a->max_ops, "split kernels above this size")->capture_default_str();
  sub.add_option("--union-slack", a->union_slack,
                 "merge sparsity patterns whose union adds at most this fraction of terms")
      ->capture_default_str();
  sub.add_option("--jacobian", a->jacobian_order, "add derivative outputs of order 1 or 2")
      ->check(CLI::Range(1, 2));
  sub.add_option("--jacobian-of", a->jacobian_of, "outputs to differentiate (default: all)");
  sub.add_option("--jacobian-wrt", a->jacobian_wrt, "inputs to differentiate by (default: all)");
  sub.add_option("--name", a->name, "module name (default: the output's stem)");
  sub.add_option("--linker", a->linker, "compiler driver that links the .so")->capture_default_str();
  sub.add_flag("--time-passes", a->time_passes, "print the time of every stage");
  sub.add_option("--max-error", a->max_error,
                 "choose per path the lowest degree (up to --degree, default 9) and the precision whose "
                 "sensor position stays within this bound of the exact trace, e.g. 50um (docs/tradeoff.md)");
  sub.add_option("--max-error-rays", a->max_error_rays, "plausible sample rays per path for --max-error")
      ->capture_default_str()->check(CLI::Range(16, 100000));
  sub.add_option("--max-error-domain", a->max_error_domain,
                 "share of the normalized input domain sampled for --max-error (1: all of it)")
      ->capture_default_str()->check(CLI::Range(0.01, 1.0));
  sub.add_flag("-q,--quiet", a->quiet, "no progress bar");
  auto fit = std::make_shared<cli::FitCliOptions>();
  cli::add_fit_options(sub, *fit);
  auto measure = std::make_shared<cli::MeasureCliOptions>();
  CLI::Option_group* measure_group = cli::add_measure_options(sub, *measure);

  return [a, fit, measure, measure_group]() -> int {
    using clock = std::chrono::steady_clock;
    auto start = clock::now();
    if (a->lens.empty() == a->from_poly.empty()) {
      std::cerr << "polyc compile: error: give a lens file or --from-poly FILE (one of them)\n";
      return cli::kUsage;
    }
    if (!a->from_poly.empty() && measure_group->count_all() > 0) {
      std::cerr << "polyc compile: error: --measure needs the lens; with --from-poly each path keeps the "
                   "accuracy its CSV's '# accuracy' lines give\n";
      return cli::kUsage;
    }
    const auto device_format = codegen::opencl::format_for_target(a->target);
    if (a->target != "native" && !device_format) {
      std::cerr << "polyc compile: error: unknown target '" << a->target
                << "' (this build knows: native, spir, spirv, opencl-c)\n";
      return cli::kUsage;
    }

    cli::LensStages stages;
    std::vector<poly::PolySystem> systems;
    try {
      if (!a->from_poly.empty()) {
        auto t0 = clock::now();
        std::ifstream in(a->from_poly);
        if (!in) {
          std::cerr << a->from_poly << ": error: cannot open\n";
          return cli::kError;
        }
        systems = poly::read_csv(in, a->from_poly);
        stages.parse = std::chrono::duration<double>(clock::now() - t0).count();
      } else {
        cli::ErrorBound bound;
        if (!a->max_error.empty()) bound.max_error_mm = cli::parse_length_mm(a->max_error);
        bound.rays = a->max_error_rays;
        bound.domain = a->max_error_domain;
        cli::LensSystems built = cli::build_systems(a->lens, a->degree, bound, stages);
        systems = std::move(built.systems);
        if (!built.report.empty()) std::cerr << built.report;
        // Every compiled path carries its measured error (PolySystem::accuracy → polyc_path);
        // --fit replaces the Taylor systems it fits by the fits and reports both errors.
        if (cli::measures(*fit, *measure)) {
          const auto t0 = clock::now();
          const LensFile file = frontend::load_lens(a->lens);
          const auto comparison =
              fit::fit_lens_systems(file.lens, file.scene, systems, cli::lens_measure_options(*fit, *measure, systems.size()));
          if (fit->norm == "taylor") std::cerr << fit::format_accuracy(systems);
          else if (!fit->norm.empty()) std::cerr << fit::format_accuracy(systems, comparison);
          stages.measure = std::chrono::duration<double>(clock::now() - t0).count();
        }
        if (built.use_double && a->precision == "float") {
          std::cerr << "  (switching to double precision: float rounding would exceed the bound)\n";
          a->precision = "double";
        }
      }
    } catch (const std::exception& e) {
      std::cerr << e.what() << "\n";
      return cli::kError;
    }
    if (a->jacobian_order > 0)
      for (poly::PolySystem& s : systems)
        s = codegen::with_derivatives(s, split_list(a->jacobian_of), split_list(a->jacobian_wrt),
                                      a->jacobian_order);

    const std::string source = a->from_poly.empty() ? a->lens : a->from_poly;
    const char* ext = a->emit == "so" ? ".so" : a->emit == "obj" ? ".o" : a->emit == "llvm" ? ".ll" : ".s";
    if (device_format && a->emit == "so") ext = codegen::opencl::file_extension(*device_format);
    std::string output = a->output.empty()
                             ? std::filesystem::path(source).stem().string() + ext
                             : a->output;
    codegen::Options o;
    o.precision = a->precision == "double" ? codegen::Precision::f64 : codegen::Precision::f32;
    o.shape = a->shape == "constants" ? codegen::CodeShape::folded_constants
                                      : codegen::CodeShape::shared_tables;
    o.vector_width = a->width;
    o.opt_level = a->opt;
    o.ir_opt_level = a->ir_passes;
    o.fast_isel = a->fast_isel;
    o.threads = std::max(1u, a->threads);
    o.cpu = a->cpu;
    o.features = a->features;
    o.union_slack = a->union_slack;
    o.max_function_ops = std::max(50u, a->max_ops);
    o.module_name = !a->name.empty() ? a->name
                    : output == "-" ? std::filesystem::path(source).stem().string()
                                    : std::filesystem::path(output).stem().string();
    auto bar = std::make_shared<ProgressBar>();
    if (!a->quiet && isatty(2) && systems.size() > 50)
      o.progress = [bar](std::size_t d, std::size_t t) { bar->update(d, t); };

    if (device_format)
      return cli::compile_device_code_file(
          systems, o,
          {*device_format, a->emit, output, a->width, a->header, a->time_passes,
           stages.parse + stages.paths + stages.expansion + stages.passes + stages.measure});

    codegen::CompileReport report;
    if (a->emit == "so") {
      codegen::compile_shared_object(systems, o, output, &report, a->linker);
    } else {
      codegen::EmitKind kind = a->emit == "obj"    ? codegen::EmitKind::object
                               : a->emit == "llvm" ? codegen::EmitKind::llvm
                                                   : codegen::EmitKind::assembly;
      std::string text = codegen::emit(systems, o, kind, &report);
      if (output == "-") {
        std::cout << text;
      } else {
        std::ofstream out(output, std::ios::binary);
        out << text;
        if (!out) {
          std::cerr << output << ": error: cannot write\n";
          return cli::kError;
        }
      }
    }
    if (a->header) {
      std::string header = std::filesystem::path(output).replace_extension(".h").string();
      std::ofstream h(header);
      h << codegen::c_header(systems, o);
      if (!h) {
        std::cerr << header << ": error: cannot write\n";
        return cli::kError;
      }
    }
    double total = std::chrono::duration<double>(clock::now() - start).count();
    if (a->time_passes) {
      const auto& t = report.times;
      auto line = [](const char* stage, double s) {
        std::fprintf(stderr, "  %-14s %9.2f ms\n", stage, s * 1e3);
      };
      std::fprintf(stderr, "polyc compile: %zu paths, %zu kernels (%zu pattern terms for %zu path "
                           "terms), %zu functions in %zu modules, %zu IR instructions, %u lanes\n",
                   report.paths, report.kernels, report.pattern_terms, report.path_terms,
                   report.functions, report.modules, report.ir_instructions, report.vector_width);
      line("parse", stages.parse);
      line("paths", stages.paths);
      line("expansion", stages.expansion);
      line("passes", stages.passes);
      line("measure", stages.measure);
      line("plan", t.plan);
      line("IR build", t.ir_build);
      line("optimization", t.optimization);
      line("machine code", t.machine_code);
      line("link", t.link);
      line("total (wall)", total);
      std::fprintf(stderr, "  (IR build, optimization and machine code are summed over %u threads)\n",
                   o.threads);
    }
    return cli::kOk;
  };
});

} // namespace
