// TargetDescription: what the kernel-body IR builder needs to know about a target, so that the
// CPU JIT and the OpenCL back end (SPIR, address spaces, kernel calling convention) share it.
#pragma once

namespace polyc::codegen {

enum class Precision { f32, f64 };

enum class CallingConvention { c, spir_kernel, spir_func };

// How a multiply-add is written in IR. fmuladd lets the code generator fuse where the target has
// FMA (one instruction) and stay exact elsewhere; fma forces fusion (a libcall without FMA
// hardware); contract writes fmul + fadd carrying the `contract` flag (never `nsz`: it makes
// instruction selection an order of magnitude slower in LLVM 15).
enum class MultiplyAdd { fmuladd, fma, contract };

struct TargetDescription {
  Precision precision = Precision::f32;
  unsigned vector_width = 8;          // lanes of <W x T>; 1 emits scalar code
  unsigned pointer_address_space = 0; // 1 for OpenCL __global buffers
  CallingConvention calling_convention = CallingConvention::c;
  MultiplyAdd multiply_add = MultiplyAdd::fmuladd;
  // Whether a multiply-add can take a broadcast scalar as its memory operand at no cost (AVX-512's
  // embedded broadcast, {1toN}). Where it cannot (AVX2: a separate vbroadcastss per coefficient,
  // about 20 % on Zen 3), the CPU kernel broadcasts its table once per call into full vectors.
  bool broadcast_operands = true;
  unsigned vector_registers = 32; // architectural vector registers (AVX-512: 32, AVX2/SSE: 16)
};

inline unsigned scalar_bytes(Precision p) { return p == Precision::f64 ? 8 : 4; }

} // namespace polyc::codegen
