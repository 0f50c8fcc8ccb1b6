// The "source path" this design avoids, kept for comparison: the same kernels (same plan, same
// monomial walk in the tree's emission order, or with Options::walk horner the same Horner tries)
// written as C for a C compiler. bench/ measures compile time and speed against the IR path; no
// polyc target depends on it.
#pragma once
#include "compiler/codegen/codegen.h"

#include <span>
#include <string>

namespace polyc::codegen {

// A C file with one function per kernel, with the polyc_kernel_fn signature (a scalar loop over
// rays, restrict pointers, so the C compiler vectorizes it), the coefficient tables, and
//   const polyc_kernel_fn polyc_c_kernels[];   const void* const polyc_c_tables[];
//   const unsigned polyc_c_path_kernel[];      const unsigned polyc_c_num_paths;
std::string c_source(std::span<const poly::PolySystem> systems, const Options& options);

} // namespace polyc::codegen
