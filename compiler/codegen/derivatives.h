// Derivative outputs: the Jacobian (and higher derivatives) of a system's outputs with respect to
// its physical inputs, as extra sparse polynomials the kernels evaluate with everything else.
#pragma once
#include "compiler/poly/poly_system.h"

#include <string>
#include <vector>

namespace polyc::codegen {

// The derivative of `output` with respect to physical input `input`: each term c·u^e becomes
// c·e_k·u^(e - e_k) / scale_k (u = (p - offset) / scale, so du/dp = 1/scale).
poly::Output derivative(const poly::Output& output, const poly::PolySystem& system, int input);

// `system` with appended outputs "d(o)/d(i)" for every named output o and input i (all when a
// list is empty); order 2 also appends "d2(o)/d(i)d(j)" for i <= j. Throws CodegenError on an
// unknown name or an order outside 1..2.
poly::PolySystem with_derivatives(const poly::PolySystem& system, const std::vector<std::string>& outputs = {},
                                  const std::vector<std::string>& inputs = {}, int order = 1);

} // namespace polyc::codegen
