// The OpenCL part of `polyc compile`: --target=spir|spirv|opencl-c writes device code (.bc, .spv,
// .cl; --emit=llvm the SPIR module as text) and, with --emit-header, the host header with the
// tables. Header-only: cmd_compile.cpp is the only user.
#pragma once
#include "commands.h"

#include "compiler/codegen/opencl/opencl.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace polyc::cli {

struct DeviceCompileRequest {
  codegen::opencl::CodeFormat format;
  std::string emit, output;
  unsigned rays_per_work_item = 0; // --vector-width; 0: 1
  bool header = false, time_passes = false;
  double front_end_seconds = 0; // parse + paths + expansion + passes, for --time-passes
};

inline int compile_device_code_file(const std::vector<poly::PolySystem>& systems, const codegen::Options& cpu,
                                    const DeviceCompileRequest& r) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  if (r.emit != "so" && r.emit != "llvm") {
    std::cerr << "polyc compile: error: --emit=" << r.emit
              << " is for the native target; with --target=" << runtime::opencl::format_name(r.format)
              << " use --emit=so (the device code) or llvm\n";
    return kUsage;
  }
  if (r.emit == "llvm" && r.format == codegen::opencl::CodeFormat::opencl_c) {
    std::cerr << "polyc compile: error: --target=opencl-c writes OpenCL C, not LLVM IR; use "
                 "--target=spir --emit=llvm for the SPIR module\n";
    return kUsage;
  }
  auto options = codegen::opencl::DeviceOptions::from(cpu, r.format);
  if (r.rays_per_work_item) options.vector_width = r.rays_per_work_item;
  codegen::opencl::DeviceReport report;
  codegen::opencl::ProgramImage image;
  std::string bytes;
  try {
    if (r.emit == "llvm") {
      bytes = codegen::opencl::spir_module_text(systems, options);
    } else {
      image = codegen::opencl::compile_device_code(systems, options, &report);
      bytes = image.code;
    }
  } catch (const std::exception& e) {
    std::cerr << "polyc compile: error: " << e.what() << "\n";
    return kError;
  }
  if (r.output == "-") {
    std::cout << bytes;
  } else {
    std::ofstream out(r.output, std::ios::binary);
    out << bytes;
    if (!out) {
      std::cerr << r.output << ": error: cannot write\n";
      return kError;
    }
  }
  if (r.header) {
    if (r.emit == "llvm") image = codegen::opencl::compile_device_code(systems, options, &report);
    const std::string header = r.output == "-" ? options.module_name + ".h"
                                               : std::filesystem::path(r.output).replace_extension(".h").string();
    std::ofstream h(header);
    h << codegen::opencl::host_header(image);
    if (!h) {
      std::cerr << header << ": error: cannot write\n";
      return kError;
    }
  }
  if (r.time_passes) {
    auto line = [](const char* stage, double s) { std::fprintf(stderr, "  %-14s %9.2f ms\n", stage, s * 1e3); };
    std::fprintf(stderr, "polyc compile: %zu paths, %zu kernels, %zu IR instructions, %zu bytes of %s\n", report.paths,
                 report.kernels, report.ir_instructions, report.code_bytes, runtime::opencl::format_name(r.format));
    line("front end", r.front_end_seconds);
    line("plan", report.plan);
    line("IR build", report.ir_build);
    line("validation", report.validation);
    line("optimization", report.optimization);
    line("serialization", report.serialization);
    line("total (wall)", std::chrono::duration<double>(clock::now() - start).count() + r.front_end_seconds);
  }
  return kOk;
}

} // namespace polyc::cli
