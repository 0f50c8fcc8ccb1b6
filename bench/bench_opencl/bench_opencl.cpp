// OpenCL back end benchmark: time from PolySystems to a built cl_program that has run once, SPIR
// bitcode against OpenCL C source, for both code shapes (shared kernels + tables, constants
// folded per path), beside the CPU JIT; then kernel throughput on the OpenCL device (PoCL's CPU
// device here) against the native JIT on the same machine. Prints Markdown tables.
//   bench_opencl [--lens FILE] [--degree N] [--rays N] [--all-rays N] [--repeat N]
//                [--device SPEC] [--work-group N] [--spir-ir-opt 0..3] [--pocl-cache] [--no-build]
//                [--no-constants]
// PoCL's kernel cache is off (POCL_KERNEL_CACHE=0) unless --pocl-cache: every build is cold.
#include "compiler/codegen/codegen.h"
#include "compiler/codegen/opencl/opencl.h"
#include "compiler/driver/driver.h"
#include "frontend/load.h"
#include "polyc/module.h"
#include "runtime/opencl/executor.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

using namespace polyc;
using runtime::opencl::CodeFormat;

namespace {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Args {
  std::string lens = std::string(POLYC_SOURCE_DIR) + "/lenses/canon-anamorphic-42.lens";
  std::string device;
  int degree = 3, repeat = 3;
  std::size_t rays = 1 << 18, all_rays = 8192, work_group = 0;
  int spir_ir_opt = 0; // LLVM passes on the SPIR module before PoCL sees it
  bool pocl_cache = false, build = true, constants = true;
};

bool parse(int argc, char** argv, Args& a) {
  for (int i = 1; i < argc; ++i) {
    std::string k = argv[i];
    auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* v = nullptr;
    if (k == "--pocl-cache" || k == "--no-build" || k == "--no-constants") {
      (k == "--pocl-cache" ? a.pocl_cache : k == "--no-build" ? a.build : a.constants) = k == "--pocl-cache";
      continue;
    }
    if (!(v = value())) return false;
    if (k == "--lens") a.lens = v;
    else if (k == "--device") a.device = v;
    else if (k == "--degree") a.degree = std::atoi(v);
    else if (k == "--repeat") a.repeat = std::max(1, std::atoi(v));
    else if (k == "--rays") a.rays = std::strtoull(v, nullptr, 10);
    else if (k == "--all-rays") a.all_rays = std::strtoull(v, nullptr, 10);
    else if (k == "--work-group") a.work_group = std::strtoull(v, nullptr, 10);
    else if (k == "--spir-ir-opt") a.spir_ir_opt = std::atoi(v);
    else return false;
  }
  return true;
}

// Uniform over every input's normalized domain, as float SoA.
std::vector<std::vector<float>> rays_for(const poly::PolySystem& s, std::size_t n) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<std::vector<float>> in(s.inputs.size(), std::vector<float>(n));
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t v = 0; v < s.inputs.size(); ++v)
      in[v][r] = static_cast<float>(s.inputs[v].offset + s.inputs[v].scale * u(rng));
  return in;
}

struct BuildRow {
  double codegen = 0, create_build = 0, first_run = 0, total = 0;
  std::size_t kernels = 0, bytes = 0;
};

BuildRow build_once(const std::vector<poly::PolySystem>& systems, codegen::CodeShape shape, CodeFormat format,
                    const Args& a) {
  codegen::Options cpu;
  cpu.shape = shape;
  auto options = codegen::opencl::DeviceOptions::from(cpu, format);
  options.module_name = "bench";
  options.ir_opt_level = a.spir_ir_opt;
  // A fresh executor: nothing cached in this process (and PoCL's disk cache is off).
  runtime::opencl::ExecutorOptions eo;
  eo.device = a.device;
  eo.work_group = a.work_group;
  runtime::opencl::Executor executor(eo);
  BuildRow row;
  const double t0 = now_s();
  codegen::opencl::DeviceReport report;
  auto image = codegen::opencl::compile_device_code(systems, options, &report);
  row.codegen = now_s() - t0;
  runtime::opencl::BuildTimes times;
  executor.build(image, &times);
  row.create_build = times.create + times.build + times.kernels;
  row.first_run = times.first_run;
  row.total = now_s() - t0;
  row.kernels = image.kernels.size();
  row.bytes = image.code.size();
  return row;
}

// SPIR and OpenCL C alternately, `repeat` times each; the run with the median total per format.
std::vector<BuildRow> time_builds(const std::vector<poly::PolySystem>& systems, codegen::CodeShape shape,
                                  const std::vector<CodeFormat>& formats, int repeat, const Args& a) {
  std::vector<std::vector<BuildRow>> runs(formats.size());
  for (int r = 0; r < repeat; ++r)
    for (std::size_t f = 0; f < formats.size(); ++f) runs[f].push_back(build_once(systems, shape, formats[f], a));
  std::vector<BuildRow> rows;
  for (auto& v : runs) {
    std::sort(v.begin(), v.end(), [](const BuildRow& x, const BuildRow& y) { return x.total < y.total; });
    rows.push_back(v[v.size() / 2]);
  }
  return rows;
}

double time_jit(const std::vector<poly::PolySystem>& systems, codegen::CodeShape shape, int repeat,
                std::size_t* kernels) {
  std::vector<double> t;
  for (int r = 0; r < repeat; ++r) {
    codegen::Options cpu;
    cpu.shape = shape;
    codegen::CompileReport report;
    const double t0 = now_s();
    runtime::Module m = codegen::compile_jit(systems, cpu, &report);
    t.push_back(now_s() - t0);
    *kernels = report.kernels;
  }
  return median(t);
}

} // namespace

int main(int argc, char** argv) {
  Args a;
  if (!parse(argc, argv, a)) {
    std::fprintf(stderr,
                 "usage: bench_opencl [--lens FILE] [--degree N] [--rays N] [--all-rays N] "
                 "[--repeat N] [--device SPEC] [--work-group N] [--spir-ir-opt 0..3] [--pocl-cache] [--no-build] "
                 "[--no-constants]\n");
    return 2;
  }
  if (!a.pocl_cache) setenv("POCL_KERNEL_CACHE", "0", 1);
  try {
    driver::Options po;
    po.scene.degree = a.degree;
    po.scene.image_path = po.scene.ghosts = true;
    LensFile file = frontend::load_lens(a.lens);
    const double t0 = now_s();
    const driver::Compilation model = driver::compile(std::move(file), po);
    const double t_paths = now_s() - t0;
    const auto& systems = model.systems;
    std::size_t terms = 0;
    for (const auto& s : systems) terms += static_cast<std::size_t>(s.total_terms());

    runtime::opencl::ExecutorOptions eo;
    eo.device = a.device;
    eo.work_group = a.work_group;
    runtime::opencl::Executor executor(eo);
    std::printf("lens %s, degree %d: %zu paths (%zu terms), paths stage %.2f s; device %s; PoCL kernel cache %s\n\n",
                a.lens.c_str(), a.degree, systems.size(), terms, t_paths, executor.device().label().c_str(),
                a.pocl_cache ? "on" : "off");

    // ---- PolySystems → built program that has run once --------------------------------------
    // PoCL's one-time start (kernel library, LLVM initialization) is paid by the first build of
    // each kind in a process: pay it with the image path alone, so no row below is charged.
    {
      const double t0 = now_s();
      const std::vector<poly::PolySystem> image_only{systems.front()};
      for (CodeFormat f : {CodeFormat::spir, CodeFormat::opencl_c})
        build_once(image_only, codegen::CodeShape::shared_tables, f, a);
      std::printf("PoCL start-up (first SPIR and OpenCL C builds of the process, not counted below): %.2f s\n\n",
                  now_s() - t0);
    }
    std::printf("| shape | target | kernels | code bytes | device code s | create+build s | first run s | "
                "PolySystems → first results s |\n|---|---|---|---|---|---|---|---|\n");
    const std::vector<CodeFormat> formats{CodeFormat::spir, CodeFormat::opencl_c};
    for (auto shape : {codegen::CodeShape::shared_tables, codegen::CodeShape::folded_constants}) {
      if (!a.build || (shape == codegen::CodeShape::folded_constants && !a.constants)) continue;
      const bool tables = shape == codegen::CodeShape::shared_tables;
      const char* shape_name = tables ? "tables" : "constants";
      // Folded constants: hundreds of kernels that PoCL compiles one by one; measured once.
      const int repeat = tables ? a.repeat : 1;
      const auto rows = time_builds(systems, shape, formats, repeat, a);
      for (std::size_t f = 0; f < formats.size(); ++f) {
        const BuildRow& r = rows[f];
        std::printf("| %s | %s | %zu | %zu | %.3f | %.3f | %.3f | %.3f |\n", shape_name,
                    runtime::opencl::format_name(formats[f]), r.kernels, r.bytes, r.codegen, r.create_build,
                    r.first_run, r.total);
      }
      std::size_t kernels = 0;
      const double jit = time_jit(systems, shape, repeat, &kernels);
      std::printf("| %s | native JIT | %zu | – | – | – | – | %.3f |\n", shape_name, kernels, jit);
      std::fflush(stdout);
    }

    // ---- throughput ----------------------------------------------------------------------
    codegen::Options cpu;
    runtime::Module jit = codegen::compile_jit(systems, cpu);
    struct Variant {
      const char* label;
      CodeFormat format;
      unsigned width;
    };
    const Variant variants[] = {{"SPIR W=1", CodeFormat::spir, 1},
                                {"SPIR W=8", CodeFormat::spir, 8},
                                {"SPIR W=16", CodeFormat::spir, 16},
                                {"OpenCL C W=1", CodeFormat::opencl_c, 1}};
    std::printf("\nThroughput, float, shared tables. 'device' excludes host↔device copies (rays resident), "
                "'eval' includes them. ns per path-ray (lower is better).\n\n");
    std::printf("| workload | path-rays | JIT 1 thread | JIT 2 threads |");
    for (const Variant& v : variants) std::printf(" %s device | %s eval |", v.label, v.label);
    std::printf("\n|---|---|---|---|");
    for (std::size_t i = 0; i < std::size(variants); ++i) std::printf("---|---|");
    std::printf("\n");

    struct Workload {
      const char* name;
      std::vector<std::uint32_t> paths;
      std::size_t rays;
    };
    std::vector<Workload> workloads(2);
    workloads[0] = {"image path", {0}, a.rays};
    workloads[1] = {"all paths", {}, a.all_rays};
    for (std::uint32_t p = 0; p < systems.size(); ++p) workloads[1].paths.push_back(p);

    std::vector<std::shared_ptr<runtime::opencl::Program>> programs;
    for (const Variant& v : variants) {
      auto o = codegen::opencl::DeviceOptions::from(cpu, v.format);
      o.vector_width = v.width;
      programs.push_back(executor.build(codegen::opencl::compile_device_code(systems, o)));
    }
    for (const Workload& w : workloads) {
      auto in = rays_for(systems[w.paths[0]], w.rays);
      std::vector<const void*> in_ptr;
      for (auto& v : in) in_ptr.push_back(v.data());
      std::size_t rows = 0;
      for (std::uint32_t p : w.paths) rows += systems[p].outputs.size();
      std::vector<std::vector<float>> out(rows, std::vector<float>(w.rays));
      std::vector<void*> out_ptr;
      for (auto& v : out) out_ptr.push_back(v.data());
      const double path_rays = static_cast<double>(w.rays) * static_cast<double>(w.paths.size());
      auto ns = [&](auto&& f) {
        std::vector<double> t;
        for (int r = 0; r < a.repeat; ++r) {
          const double t0 = now_s();
          f();
          t.push_back(now_s() - t0);
        }
        return median(t) * 1e9 / path_rays;
      };
      // One path: its rays split over the threads; many paths: the paths split over them.
      auto jit_paths = [&](std::size_t begin, std::size_t end) {
        std::size_t row = 0;
        for (std::size_t i = 0; i < begin; ++i) row += jit.paths()[w.paths[i]].num_outputs;
        for (std::size_t i = begin; i < end; ++i) {
          const polyc_path& path = jit.paths()[w.paths[i]];
          jit.eval(path, reinterpret_cast<const float* const*>(in_ptr.data()),
                   reinterpret_cast<float* const*>(out_ptr.data() + row), w.rays);
          row += path.num_outputs;
        }
      };
      auto jit_run = [&](unsigned threads) {
        if (threads == 1) return jit_paths(0, w.paths.size());
        if (w.paths.size() == 1)
          return jit.eval_parallel(jit.paths()[w.paths[0]], in_ptr.data(), out_ptr.data(), w.rays, threads);
        std::thread other([&] { jit_paths(w.paths.size() / 2, w.paths.size()); });
        jit_paths(0, w.paths.size() / 2);
        other.join();
      };
      std::printf("| %s | %.3g | %.2f | %.2f |", w.name, path_rays, ns([&] { jit_run(1); }), ns([&] { jit_run(2); }));
      for (auto& program : programs) {
        program->upload(in_ptr.data(), in_ptr.size(), w.rays);
        program->run(w.paths); // once before timing (buffers sized)
        const double device = ns([&] { program->run(w.paths); });
        const double eval = ns([&] { program->eval(w.paths, in_ptr.data(), out_ptr.data(), w.rays); });
        std::printf(" %.2f | %.2f |", device, eval);
      }
      std::printf("\n");
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_opencl: %s\n", e.what());
    return 1;
  }
  return 0;
}
