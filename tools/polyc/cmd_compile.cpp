// `polyc compile`: lens (or polynomial CSV) → shared object / object / LLVM IR / assembly, through
// the one pipeline (compiler/driver) and the code generator, with per-stage dumps
// (--print-after) and times (--time-passes), -O levels, precision, code shape and target options.
#include "commands.h"
#include "fit_options.h" // --fit: domain-fitted polynomials, --measure: their accuracy (compiler/fit)
#include "opencl_compile.h"
#include "scene_options.h"

#include "compiler/camera/camera.h"
#include "compiler/camera/camera_fit.h"
#include "compiler/codegen/codegen.h"
#include "compiler/codegen/derivatives.h"
#include "compiler/driver/lower.h"
#include "compiler/poly/print.h"
#include "frontend/text_util.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>

namespace {
using namespace polyc;


struct CompileArgs {
  std::string lens, from_poly, output, emit = "so", target = "native", precision = "float", shape = "tables",
                                       cpu = "native", features, name, linker = "cc", jacobian_of, jacobian_wrt,
                                       max_error, field_map, walk = "auto";
  int opt = 2, ir_passes = 0, degree = -1, jacobian_order = 0, max_error_rays = 256;
  unsigned width = 0, threads = 2, max_ops = 2500;
  double union_slack = 0.25, max_error_domain = 1.0, camera_focus_shift = 0.0, camera_focus_range = 0.0;
  bool header = false, quiet = false, fast_isel = false, camera = false, small_calls = false;
  std::string camera_front = "auto", camera_domain = "auto";
  int camera_aperture_degree = 0, camera_fit_degree = 11;
  std::size_t camera_fit_flops = 0;
  bool camera_fit_apertures = false;
  cli::FitCliOptions fit;
  cli::MeasureCliOptions measure;
  CLI::Option_group* measure_group = nullptr;
  cli::StageHookOptions hook;
  cli::LoadFlags load; // --repair, --focus
};

// A one-line progress bar on stderr for long compiles (only on a terminal).
struct ProgressBar {
  std::mutex mutex;
  void update(std::size_t done, std::size_t total) {
    std::lock_guard lock(mutex);
    int width = 30, filled = static_cast<int>(width * done / std::max<std::size_t>(total, 1));
    std::fprintf(stderr, "\rcompiling [%s%s] %zu/%zu modules", std::string(filled, '#').c_str(),
                 std::string(width - filled, ' ').c_str(), done, total);
    if (done == total) std::fprintf(stderr, "\n");
  }
};

void add_compile_options(CLI::App& sub, CompileArgs& a) {
  sub.add_option("lens", a.lens, "lens file (.lens, .fx, .dat, .zmx)");
  sub.add_option("--from-poly", a.from_poly,
                 "compile polynomial systems from CSV (path,output,<inputs...>,coefficient)")
      ->check(CLI::ExistingFile);
  sub.add_option("-o,--output", a.output, "output file (default: <name>.so / .o / .ll / .s)");
  sub.add_option("--emit", a.emit, "so | obj | llvm | asm")
      ->capture_default_str()
      ->check(CLI::IsMember({"so", "obj", "llvm", "asm"}));
  sub.add_flag("--emit-header", a.header, "also write a C header next to the output (.h)");
  sub.add_option("-O", a.opt, "code generator optimization level 0..3")->capture_default_str()->check(CLI::Range(0, 3));
  sub.add_option("--ir-passes", a.ir_passes,
                 "LLVM IR pass pipeline level 0..3 (0: none; the IR is emitted ready for the code generator)")
      ->capture_default_str()
      ->check(CLI::Range(0, 3));
  sub.add_option("--target", a.target,
                 "native | spir | spirv | opencl-c (OpenCL device code: --emit=so writes the .bc, "
                 ".spv or .cl, --emit=llvm the SPIR module; --vector-width is rays per work-item)")
      ->capture_default_str();
  sub.add_option("--degree", a.degree, "truncation degree (default: the scene's)")->check(CLI::Range(1, 15));
  sub.add_option("--field-map", a.field_map,
                 "direction inputs: cosines (dx, dy) | equidistant | stereographic | equisolid (field-angle "
                 "coordinates theta_x, stereo_x, equisolid_x, ...: polyc_field_coordinates converts) | auto")
      ->check(CLI::IsMember({"cosines", "equidistant", "stereographic", "equisolid", "auto"}));
  cli::add_load_options(sub, a.load);
  sub.add_option("--precision", a.precision, "float | double")
      ->capture_default_str()
      ->check(CLI::IsMember({"float", "double"}));
  sub.add_option("--shape", a.shape,
                 "tables: kernels shared by sparsity pattern, coefficient tables as data; "
                 "constants: one function per path with coefficients folded in")
      ->capture_default_str()
      ->check(CLI::IsMember({"tables", "constants"}));
  sub.add_option("--vector-width", a.width, "lanes per vector (default: from the CPU)");
  sub.add_option("--cpu", a.cpu, "target CPU (native: this host)")->capture_default_str();
  sub.add_option("--features", a.features, "target features, e.g. +avx2,-avx512f");
  sub.add_option("--threads,-j", a.threads, "modules compiled in parallel")->capture_default_str();
  sub.add_option("--max-function-ops", a.max_ops, "split kernels above this size")->capture_default_str();
  sub.add_option("--union-slack", a.union_slack,
                 "merge sparsity patterns whose union adds at most this fraction of terms")
      ->capture_default_str();
  sub.add_option("--jacobian", a.jacobian_order, "add derivative outputs of order 1 or 2")->check(CLI::Range(1, 2));
  sub.add_option("--jacobian-of", a.jacobian_of, "outputs to differentiate (default: all)");
  sub.add_option("--jacobian-wrt", a.jacobian_wrt, "inputs to differentiate by (default: all)");
  sub.add_option("--name", a.name, "module name (default: the output's stem)");
  sub.add_option("--linker", a.linker, "compiler driver that links the .so")->capture_default_str();
  sub.add_flag("--fast-isel", a.fast_isel, "FastISel instead of SelectionDAG");
  sub.add_flag(
      "--small-calls", a.small_calls,
      "also a direct form of the AVX2 kernels for calls of fewer than 4 ray vectors, e.g. a camera called per ray: "
      "calls of 1-8 rays 1.7-2.8x faster, for about 1.5-1.8x the machine-code time");
  sub.add_option("--walk", a.walk,
                 "how kernels walk their terms: auto (Horner tries where a kernel is tiled on an AVX2 target, the "
                 "shared monomial tree elsewhere), monomials, horner")
      ->check(CLI::IsMember({"auto", "monomials", "horner"}))
      ->capture_default_str();
  cli::add_stage_hook_options(sub, a.hook, true);
  sub.add_option("--max-error", a.max_error,
                 "choose per path the lowest degree (up to --degree, default 9) and the precision whose "
                 "sensor position stays within this bound of the exact trace, e.g. 50um (docs/tradeoff.md)");
  sub.add_option("--max-error-rays", a.max_error_rays, "plausible sample rays per path for --max-error")
      ->capture_default_str()
      ->check(CLI::Range(16, 100000));
  sub.add_option("--max-error-domain", a.max_error_domain,
                 "share of the normalized input domain sampled for --max-error (1: all of it)")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 1.0));
  sub.add_flag("-q,--quiet", a.quiet, "no progress bar");
  sub.add_flag("--camera", a.camera,
               "also build the camera path (inputs x_sensor, y_sensor, u, v; outputs the ray towards the scene, "
               "T, weight, apertureK; degree --degree, default 7; --fit lsq|minimax refits it over the whole "
               "sensor x aperture too; --focus places its sensor as every path's; docs/camera.md)");
  sub.add_option("--camera-focus-shift", a.camera_focus_shift,
                 "the camera path's sensor moved this many mm along the axis from the lens's sensor plane (> 0: "
                 "away from the lens), as polyc camera --focus-shift")
      ->capture_default_str();
  sub.add_option("--camera-focus-range", a.camera_focus_range,
                 "make the sensor shift an input of the camera path ('focus', mm) over --camera-focus-shift +- "
                 "this, so a renderer refocuses without recompiling")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--camera-front", a.camera_front,
                 "the camera path's ray: vertex (at the first vertex plane) | surface (at its hit on the first "
                 "surface, outputs x, y, sx, sy (stereographic), z) | auto (surface for a lens whose image circle "
                 "is smaller than the frame); docs/abi.md")
      ->capture_default_str()
      ->check(CLI::IsMember({"vertex", "surface", "auto"}));
  sub.add_option("--camera-domain", a.camera_domain,
                 "the camera path's domain: frame | circle (the image circle, output 'circle' > 1: no ray) | auto")
      ->capture_default_str()
      ->check(CLI::IsMember({"frame", "circle", "auto"}));
  sub.add_option("--camera-aperture-degree", a.camera_aperture_degree,
                 "degree of the camera path's aperture outputs (0: the camera's), as polyc camera --aperture-degree")
      ->capture_default_str()
      ->check(CLI::Range(0, 13));
  sub.add_flag("--camera-fit-apertures", a.camera_fit_apertures,
               "with --fit: refit the camera path's aperture outputs too, as polyc camera --fit-apertures");
  sub.add_option("--camera-fit-flops", a.camera_fit_flops,
                 "with --fit: a sparse fit of the camera path to at most this many FLOPs per ray for its whole "
                 "system, as polyc camera --fit-flops (the image paths' budget is --fit-flops)")
      ->check(CLI::Range(std::size_t(1), std::size_t(1000000)));
  sub.add_option("--camera-fit-degree", a.camera_fit_degree,
                 "with --camera-fit-flops: the candidates' total degree, as polyc camera --fit-degree")
      ->capture_default_str()
      ->check(CLI::Range(1, 15));
  cli::add_fit_options(sub, a.fit);
  a.measure_group = cli::add_measure_options(sub, a.measure);
}

// The systems to compile: the polynomial CSV as it is, or the pipeline on the lens file (with
// --max-error's degree choice and the accuracy every compiled path carries). nullopt when the
// lens file does not load (the diagnostic printed).
std::optional<std::vector<poly::PolySystem>> front_end(CompileArgs& a, driver::Instrumentation& hook) {
  if (!a.from_poly.empty()) {
    const auto t0 = std::chrono::steady_clock::now();
    std::ifstream in(a.from_poly);
    if (!in) throw std::runtime_error(a.from_poly + ": error: cannot open");
    std::vector<poly::PolySystem> systems = poly::read_csv(in, a.from_poly);
    hook.record("read csv", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return systems;
  }
  const auto file = cli::load_lens_file(a.lens, "", &hook, a.load);
  if (!file) return std::nullopt;
  driver::Options options;
  if (a.degree > 0) options.scene.degree = a.degree;
  if (!a.field_map.empty()) options.scene.field_map = a.field_map;
  if (!a.max_error.empty()) {
    options.degree.chooser = driver::DegreeOptions::Chooser::error_bound;
    options.degree.criterion.tolerance_mm = cli::parse_length_mm(a.max_error);
    options.degree.criterion.rays = a.max_error_rays;
    options.degree.criterion.domain = a.max_error_domain;
  }
  // Every compiled path carries its measured error (PolySystem::accuracy → polyc_path); --fit
  // replaces the Taylor systems it fits by the fits and reports both errors.
  if (cli::measures(a.fit, a.measure)) options.fit = cli::lens_measure_options(a.fit, a.measure);
  driver::Compilation c = driver::compile(*file, options, &hook);
  if (!c.degree_report.empty()) std::cerr << c.degree_report;
  if (a.fit.norm == "taylor") std::cerr << fit::format_accuracy(c.systems);
  else if (!a.fit.norm.empty()) std::cerr << fit::format_accuracy(c.systems, c.accuracy);
  if (c.use_double && a.precision == "float") {
    std::cerr << "  (switching to double precision: float rounding would exceed the bound)\n";
    a.precision = "double";
  }
  if (a.camera) {
    camera::CameraOptions co;
    co.degree = a.degree > 0 ? std::min(a.degree, 13) : 7;
    co.focus_mm = a.camera_focus_shift;
    co.focus_range_mm = a.camera_focus_range;
    co.front = camera::parse_front(a.camera_front);
    co.domain = camera::parse_domain(a.camera_domain);
    co.aperture_degree = a.camera_aperture_degree;
    camera::CameraPolynomial cam = camera::build_camera(file->lens, co);
    if (a.fit.norm == "lsq" || a.fit.norm == "minimax") {
      camera::CameraFitOptions fo;
      fo.norm = a.fit.norm == "lsq" ? fit::Norm::LeastSquares : fit::Norm::Minimax;
      fo.apertures = a.camera_fit_apertures;
      fo.flop_budget = a.camera_fit_flops;
      fo.sparse_degree = a.camera_fit_degree;
      if (fo.flop_budget > 0 && !a.quiet)
        fo.progress = [](const std::string& line) { std::cerr << "polyc: " << line << "\n"; };
      camera::CameraFitReport report;
      try {
        report = camera::fit_camera(cam, fo);
      } catch (const std::exception& e) {
        throw std::runtime_error(a.lens + ": error: " + e.what());
      }
      std::cerr << "camera: " << (fo.flop_budget > 0 ? "sparse " : "") << a.fit.norm << " fit on " << report.training
                << " exact samples\n";
    }
    camera::measure_accuracy(cam, file->lens, 512);
    std::cerr << "camera: degree " << cam.system.degree << (co.vary_focus() ? ", focus an input" : "") << ", "
              << cam.system.total_terms() << " terms, " << cam.system.accuracy.method << " landing error max "
              << 1e3 * cam.system.accuracy.max_error << " um, rms " << 1e3 * cam.system.accuracy.rms_error
              << " um over " << cam.system.accuracy.rays << " samples\n";
    c.systems.push_back(std::move(cam.system));
  }
  return std::move(c.systems);
}

std::string default_output(const CompileArgs& a, const std::optional<codegen::opencl::CodeFormat>& device) {
  if (!a.output.empty()) return a.output;
  const std::string source = a.from_poly.empty() ? a.lens : a.from_poly;
  const char* ext = a.emit == "so" ? ".so" : a.emit == "obj" ? ".o" : a.emit == "llvm" ? ".ll" : ".s";
  if (device && a.emit == "so") ext = codegen::opencl::file_extension(*device);
  return std::filesystem::path(source).stem().string() + ext;
}

codegen::Options codegen_options(const CompileArgs& a, const std::string& output) {
  const std::string source = a.from_poly.empty() ? a.lens : a.from_poly;
  codegen::Options o;
  o.precision = a.precision == "double" ? codegen::Precision::f64 : codegen::Precision::f32;
  o.shape = a.shape == "constants" ? codegen::CodeShape::folded_constants : codegen::CodeShape::shared_tables;
  o.vector_width = a.width;
  o.opt_level = a.opt;
  o.ir_opt_level = a.ir_passes;
  o.fast_isel = a.fast_isel;
  o.small_calls = a.small_calls;
  o.walk = a.walk == "horner"      ? codegen::WalkChoice::horner
           : a.walk == "monomials" ? codegen::WalkChoice::monomials
                                   : codegen::WalkChoice::automatic;
  o.threads = std::max(1u, a.threads);
  o.cpu = a.cpu;
  o.features = a.features;
  o.union_slack = a.union_slack;
  o.max_function_ops = std::max(50u, a.max_ops);
  o.module_name = !a.name.empty() ? a.name
                  : output == "-" ? std::filesystem::path(source).stem().string()
                                  : std::filesystem::path(output).stem().string();
  return o;
}

// The native target: a shared object, or one module as an object, LLVM IR or assembly. False
// (the message printed) when the output cannot be written.
bool write_native(const std::vector<poly::PolySystem>& systems, const codegen::Options& o, const CompileArgs& a,
                  const std::string& output, codegen::CompileReport& report) {
  if (a.emit == "so") {
    codegen::compile_shared_object(systems, o, output, &report, a.linker);
    return true;
  }
  const codegen::EmitKind kind = a.emit == "obj"    ? codegen::EmitKind::object
                                 : a.emit == "llvm" ? codegen::EmitKind::llvm
                                                    : codegen::EmitKind::assembly;
  const std::string text = codegen::emit(systems, o, kind, &report);
  if (output == "-") {
    std::cout << text;
    return true;
  }
  std::ofstream out(output, std::ios::binary);
  out << text;
  if (!out) std::cerr << output << ": error: cannot write\n";
  return bool(out);
}

bool write_header(const std::vector<poly::PolySystem>& systems, const codegen::Options& o, const std::string& output) {
  const std::string header = std::filesystem::path(output).replace_extension(".h").string();
  std::ofstream h(header);
  h << codegen::c_header(systems, o);
  if (!h) std::cerr << header << ": error: cannot write\n";
  return bool(h);
}

void print_times(const codegen::CompileReport& report, const codegen::Options& o, driver::Instrumentation& hook,
                 double wall_s) {
  driver::record_back_end(report, hook);
  std::fprintf(stderr,
               "polyc compile: %zu paths, %zu kernels (%zu pattern terms for %zu path terms), %zu functions in %zu "
               "modules, %zu IR instructions, %u lanes\n",
               report.paths, report.kernels, report.pattern_terms, report.path_terms, report.functions, report.modules,
               report.ir_instructions, report.vector_width);
  std::fprintf(stderr, "%s  %-14s %9.2f ms\n", hook.format_times().c_str(), "total (wall)", wall_s * 1e3);
  std::fprintf(stderr, "  (IR build, optimization and machine code are summed over %u threads)\n", o.threads);
}

int run_compile(CompileArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  if (a.lens.empty() == a.from_poly.empty()) {
    std::cerr << "polyc compile: error: give a lens file or --from-poly FILE (one of them)\n";
    return cli::kUsage;
  }
  if (a.camera_fit_flops > 0 && (!a.camera || (a.fit.norm != "lsq" && a.fit.norm != "minimax"))) {
    std::cerr << "polyc compile: error: --camera-fit-flops is a sparse fit of the camera path: give --camera and "
                 "--fit lsq or --fit minimax too\n";
    return cli::kUsage;
  }
  if (!a.from_poly.empty() && a.measure_group->count_all() > 0) {
    std::cerr << "polyc compile: error: --measure needs the lens; with --from-poly each path keeps the "
                 "accuracy its CSV's '# accuracy' lines give\n";
    return cli::kUsage;
  }
  const auto device_format = codegen::opencl::format_for_target(a.target);
  if (a.target != "native" && !device_format) {
    std::cerr << "polyc compile: error: unknown target '" << a.target
              << "' (this build knows: native, spir, spirv, opencl-c)\n";
    return cli::kUsage;
  }
  driver::Instrumentation hook = a.hook.instrumentation();

  // The front end: lens → PolySystems (or the CSV's), then the derivative outputs asked for.
  std::vector<poly::PolySystem> systems;
  try {
    auto built = front_end(a, hook);
    if (!built) return cli::kError;
    systems = std::move(*built);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return cli::kError;
  }
  if (a.jacobian_order > 0)
    for (poly::PolySystem& s : systems)
      s = codegen::with_derivatives(s, frontend::split_list(a.jacobian_of), frontend::split_list(a.jacobian_wrt),
                                    a.jacobian_order);

  // The back end: plan → IR → machine code, to the target's file.
  const std::string output = default_output(a, device_format);
  codegen::Options o = codegen_options(a, output);
  auto bar = std::make_shared<ProgressBar>();
  if (!a.quiet && isatty(2) && systems.size() > 50)
    o.progress = [bar](std::size_t d, std::size_t t) { bar->update(d, t); };
  driver::print_back_end(systems, o, hook);
  if (device_format)
    return cli::compile_device_code_file(
        systems, o, {*device_format, a.emit, output, a.width, a.header, a.hook.time_passes, hook.total()});
  codegen::CompileReport report;
  if (!write_native(systems, o, a, output, report) || (a.header && !write_header(systems, o, output)))
    return cli::kError;
  if (a.hook.time_passes)
    print_times(report, o, hook, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return cli::kOk;
}

POLYC_COMMAND("compile", "Compile a lens (or polynomial systems) to a shared object or object code", [](CLI::App& sub) {
  auto a = std::make_shared<CompileArgs>();
  add_compile_options(sub, *a);
  return [a]() -> int { return run_compile(*a); };
});

} // namespace
