// ProgramImage: device code for OpenCL (SPIR bitcode, SPIR-V or OpenCL C) together with what a
// host needs to run it — kernel shapes, path names, input scaling and coefficient tables.
// Produced by compiler/codegen/opencl, consumed by the executor; no LLVM and no compiler types.
#pragma once
#include "polyc/polyc.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace polyc::runtime::opencl {

enum class CodeFormat { spir, spirv, opencl_c };

// "spir", "spirv", "opencl-c" (the polyc --target spellings).
inline const char* format_name(CodeFormat f) {
  switch (f) {
  case CodeFormat::spir: return "spir";
  case CodeFormat::spirv: return "spirv";
  case CodeFormat::opencl_c: return "opencl-c";
  }
  return "?";
}

// Every kernel of an image has this OpenCL signature (T is float or double):
//
//   kernel void NAME(global const T* in, global T* out, global const T* tables,
//                    uint stride, uint count, uint table_stride, uint out_row)
//
// Work-item (i, j) evaluates rays [i*W, i*W + W) (W = ProgramImage::vector_width) of the path
// whose table starts at tables + j * table_stride, j = get_global_id(1). Input v of ray r is
// in[v * stride + r]; output o goes to out[(out_row + (j - get_global_offset(1)) * num_outputs
// + o) * stride + r], so one launch runs a contiguous range of table slots on the same rays.
// Kernels do not test i*W < count (a branch on the work-item id stops PoCL from vectorizing
// across work-items): every launched work-item computes, so stride must be at least
// global_size(0) * W, with buffers of `stride` rays per row; lanes past `count` are padding,
// computed and ignored. `count` is passed for the record.
struct KernelImage {
  std::string name; // the OpenCL kernel name
  std::uint32_t num_inputs = 0, num_outputs = 0;
  std::uint32_t table_length = 0; // scalars per path table (0: coefficients folded into code)
  std::uint32_t num_terms = 0;    // pattern terms compiled
  std::uint32_t flops_per_ray = 0;
};

struct PathImage {
  std::string name;
  std::uint32_t kernel = 0; // index into ProgramImage::kernels
  std::uint32_t slot = 0;   // this path's table among the kernel's paths (launch index j)
  std::uint32_t degree = 0, nonzero_terms = 0;
  std::vector<std::string> input_names, output_names;
  std::vector<double> input_offsets, input_scales;
  // Measured accuracy, as polyc_path carries it: sensor position vs the exact tracer, mm.
  std::string method = "taylor";
  double max_error = -1.0, rms_error = -1.0; // < 0: not measured
  std::uint64_t error_rays = 0;              // 0: not measured
  // {1/scale, -offset/scale} per input, then one coefficient per kernel term (the layout of
  // polyc_kernel tables); kept in double and narrowed to the image's scalar type on upload.
  std::vector<double> table;
};

struct ProgramImage {
  std::string name;
  CodeFormat format = CodeFormat::spir;
  polyc_scalar scalar = POLYC_FLOAT32;
  std::uint32_t vector_width = 1;
  std::string code;          // bitcode / SPIR-V words / source text
  std::string build_options; // passed to clBuildProgram ("-x spir -spir-std=1.2" for SPIR)
  std::vector<KernelImage> kernels;
  std::vector<PathImage> paths;

  // Index of the path called `path_name`, or -1.
  int find(const std::string& path_name) const {
    for (std::size_t p = 0; p < paths.size(); ++p)
      if (paths[p].name == path_name) return static_cast<int>(p);
    return -1;
  }
};

} // namespace polyc::runtime::opencl
