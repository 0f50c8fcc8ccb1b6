// OpenCL back end: PolySystems → device code for OpenCL runtimes (PoCL on the CPU here), from the
// same kernel-body IR builder as the CPU JIT. SPIR 1.2 bitcode and SPIR-V are that IR in another
// module wrapper; OpenCL C is written from the same plan as a readable fallback. No LLVM headers.
#pragma once
#include "compiler/codegen/codegen.h"
#include "runtime/opencl/program_image.h"

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace polyc::codegen::opencl {

using runtime::opencl::CodeFormat;
using runtime::opencl::ProgramImage;

struct DeviceOptions {
  CodeFormat format = CodeFormat::spir;
  Precision precision = Precision::f32;
  CodeShape shape = CodeShape::shared_tables;
  // Rays per work-item. 1 leaves vectorization to the OpenCL compiler (PoCL packs work-items
  // into SIMD lanes itself); W > 1 writes <W x T> arithmetic per work-item.
  unsigned vector_width = 1;
  unsigned accumulators = 0;     // partial sums per output; 0: as the CPU JIT chooses
  double union_slack = 0.25;     // as Options::union_slack (same kernels as the CPU JIT)
  unsigned max_function_ops = 0; // split kernels above this many operations; 0: never
  int ir_opt_level = 0;          // LLVM passes before handing SPIR over (PoCL optimizes again)
  std::string module_name = "polyc";

  // The device options matching CPU options (precision, shape, slack, accumulators, name).
  static DeviceOptions from(const Options& cpu, CodeFormat format);
};

struct DeviceReport {
  double plan = 0, ir_build = 0, optimization = 0, validation = 0, serialization = 0, total = 0;
  std::size_t kernels = 0, paths = 0, ir_instructions = 0, code_bytes = 0;
};

// Compile `systems` into an image for the executor (runtime/opencl/executor.h) or a file
// (`polyc compile --target=spir|spirv|opencl-c`). SPIR modules are validated before they are
// returned (see validate.h); SPIR-V comes from LLVMSPIRVLib's writer. Throws CodegenError.
ProgramImage compile_device_code(std::span<const poly::PolySystem> systems, const DeviceOptions& options,
                                 DeviceReport* report = nullptr);

// "spir" | "spirv" | "opencl-c" (polyc --target) → format; nullopt for anything else.
std::optional<CodeFormat> format_for_target(std::string_view target);
// ".bc", ".spv", ".cl".
const char* file_extension(CodeFormat format);

// A C header for hosts that load the device code themselves: the kernel signature, every
// kernel's shape, and each path's kernel, slot and coefficient table as static arrays.
std::string host_header(const ProgramImage& image);

// The SPIR module as LLVM IR text, for inspection (`--emit=llvm` with an OpenCL target).
std::string spir_module_text(std::span<const poly::PolySystem> systems, const DeviceOptions& options);

// Check a SPIR module (bitcode, or LLVM IR text) the way a strict consumer would: triple,
// spir_kernel calling convention, the five kernel_arg_* metadata nodes against the arguments,
// address spaces, OpenCL/SPIR version metadata. Returns the problems found, one per line, or an
// empty string when the module is acceptable.
std::string validate_spir(const std::string& bitcode_or_text);

} // namespace polyc::codegen::opencl
