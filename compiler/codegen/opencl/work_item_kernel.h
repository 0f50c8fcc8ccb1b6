// The OpenCL form of a kernel: one work-item per W rays around the shared kernel body (the CPU
// form in cpu_kernel.h loops over a count instead). Internal to the OpenCL back end; the
// signature is the one documented in runtime/opencl/program_image.h.
#pragma once
#include "compiler/codegen/kernel_body.h"

#include <llvm/IR/Module.h>

#include <span>
#include <string>
#include <vector>

namespace polyc::codegen::opencl {

// The kernel-argument description clang attaches to every OpenCL kernel (the five
// kernel_arg_* nodes), kept next to the signature so both change together.
struct KernelArgument {
  const char* name;
  unsigned address_space; // 1: __global, 0: private (by-value scalars)
  const char* type;       // "float*", "uint", ...
  const char* qualifiers; // "restrict const", "", ...
};
std::vector<KernelArgument> kernel_arguments(Precision p);

// TargetDescription of SPIR device code with W rays per work-item.
TargetDescription spir_target(Precision p, unsigned vector_width);

// Defines the spir_kernel `kernel_symbol(k)` in `m` with its kernel_arg_* metadata. With more
// than one chunk it calls the chunk functions (emitted separately with emit_chunk_function).
llvm::Function* emit_work_item_kernel(llvm::Module& m, const TargetDescription& t, const KernelSpec& k,
                                      const KernelBody& body, const std::vector<NodeRange>& chunks,
                                      std::span<const double> folded_table);

} // namespace polyc::codegen::opencl
