// Public API of the LLVM back end: PolySystems → vectorized machine code, in memory (ORC LLJIT),
// as an object, a shared object, LLVM IR or assembly. No LLVM headers here, so tools, tests and
// hosts that embed the JIT need only this file and polyc/module.h.
#pragma once
#include "compiler/codegen/target_description.h"
#include "compiler/poly/poly_system.h"
#include "polyc/module.h"

#include <cstddef>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace polyc::codegen {

// A system the back end cannot compile (too many variables, mismatched outputs, ...), or a failing
// tool (linker); the message says which path and what to change.
struct CodegenError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class CodeShape {
  shared_tables,    // kernels specialized on the sparsity pattern, coefficients read from tables
  folded_constants, // one function per path, coefficients folded in as constants
};

// How kernels walk their terms (KernelSpec::walk): `automatic` nests them Horner-fashion in the
// kernels that are tiled on targets without broadcast operands (AVX2: 16 vector registers), where
// it is fewer operations and fits the registers (image paths of degree 5/7 in 0.84/0.79 of the
// time, camera paths of degree 7 in 0.49-0.73: docs/BENCHMARKS.md, seventh pass), and walks the
// shared monomial tree elsewhere.
enum class WalkChoice { automatic, monomials, horner };

struct Options {
  Precision precision = Precision::f32;
  CodeShape shape = CodeShape::shared_tables;
  unsigned vector_width = 0; // lanes per vector; 0 picks from the CPU (AVX-512/AVX2/SSE)
  int opt_level = 2;         // 0..3: the code generator's level (-O0 also means the fast register allocator)
  // 0..3: LLVM's IR pass pipeline. 0 (none) by default: the IR is emitted as the code generator
  // wants it, and the O2 pipeline measured 3.4x the instructions (it duplicates the kernel body
  // for the staged tail) and 4x the machine-code time for no faster code.
  int ir_opt_level = 0;
  bool fast_isel = false; // FastISel instead of SelectionDAG instruction selection
  unsigned threads = 2;   // modules compiled in parallel
  std::string cpu = "native";
  std::string features; // "+avx2,-avx512f"; empty with cpu=native means the host's features
  // Patterns are merged (missing terms become zero coefficients) when the union has at most
  // (1 + union_slack) times the terms of each side: fewer kernels, slightly more work per ray.
  double union_slack = 0.25;
  unsigned max_function_ops = 2500; // kernels above this many operations are split into chunks
  unsigned accumulators = 0;        // partial sums per output; 0: enough to hide FMA latency
  // Also compile polyc_kernel.eval_paths (many paths on the same rays, monomials shared), the
  // monomials walked in blocks of at most this many. Large blocks won (861 ghosts, degree 3:
  // 16 → 3.7, 24 → 3.3, 48 = all → 2.6 ns/ray/path; path by path 3.5): outputs are then
  // accumulated in registers and stored once, the monomials reloaded from the stack.
  bool multi_path = true;
  unsigned block_monomials = 64;
  // Also compile a direct form of the kernels that set up their coefficients as vectors per call
  // (AVX2: tiled or table-broadcasting), which takes the calls of fewer than 4 ray vectors: calls
  // of 1-8 rays 1.7-2.8x faster (a camera called per ray), for about 1.5-1.8x the machine-code
  // time of those kernels (docs/BENCHMARKS.md, sixth pass).
  bool small_calls = false;
  WalkChoice walk = WalkChoice::automatic;
  std::string module_name = "polyc";
  std::function<void(std::size_t done, std::size_t total)> progress; // called from workers
};

// CPU seconds of each back-end stage, summed over worker threads (so with 2 threads the sum can
// exceed `total`, the wall time of the whole call); `link` of a shared object is the linker's
// wall time (a child process).
struct StageTimes {
  double plan = 0, ir_build = 0, optimization = 0, machine_code = 0, link = 0, total = 0;
};

struct CompileReport {
  StageTimes times;
  std::size_t paths = 0, kernels = 0, functions = 0, modules = 0;
  std::size_t ir_instructions = 0; // after optimization
  std::size_t object_bytes = 0;
  std::size_t pattern_terms = 0; // terms summed over kernels (what is compiled)
  std::size_t path_terms = 0;    // nonzero terms summed over paths (what the lens has)
  unsigned vector_width = 0;
  std::string cpu, features;
};

// Compile into memory; the returned Module owns the JIT and stays valid while any copy lives.
runtime::Module compile_jit(std::span<const poly::PolySystem> systems, const Options& options,
                            CompileReport* report = nullptr);

// Emit objects with LLVM and link them with the system linker into a shared object that a host
// can dlopen (runtime::Module::open, or polyc.h alone). `linker` is the compiler driver used.
void compile_shared_object(std::span<const poly::PolySystem> systems, const Options& options,
                           const std::string& so_path, CompileReport* report = nullptr,
                           const std::string& linker = "cc");

enum class EmitKind { llvm, assembly, object };
// One module with everything (no partitioning), for inspection: text for llvm/assembly, the
// bytes of an ELF relocatable object for object.
std::string emit(std::span<const poly::PolySystem> systems, const Options& options, EmitKind kind,
                 CompileReport* report = nullptr);

// The kernel plan as the code generator lowers these systems with these options: kernels, their
// patterns, FLOPs, accumulators and functions, and which path uses which (--print-after=plan).
std::string describe_plan(std::span<const poly::PolySystem> systems, const Options& options);

// A C header for a compiled module: path and output indices, the descriptor declaration.
std::string c_header(std::span<const poly::PolySystem> systems, const Options& options);

// The vector width compile_jit would choose for these options on this host.
unsigned resolve_vector_width(const Options& options);
// The architectural vector registers the code generator shapes kernels for (AVX-512: 32; AVX2,
// SSE: 16).
unsigned vector_registers(const Options& options);
// "znver3 +avx2,+fma,..." as the code generator sees the target.
std::string describe_target(const Options& options);

} // namespace polyc::codegen
