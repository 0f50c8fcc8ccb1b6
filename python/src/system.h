// A polynomial system as NumPy arrays, to evaluate elsewhere (NumPy, Dr.Jit, a shader): output o
// is the sum over the terms t with output[t] == o of coefficients[t] * prod_i u_i ** exponents[t, i],
// with u_i = (p_i - offset[i]) / scale[i] of the physical input p_i.
#pragma once
#include "compiler/poly/poly_system.h"

#include <nanobind/nanobind.h>

namespace polyc::python {

nanobind::dict system_arrays(const poly::PolySystem& s);

} // namespace polyc::python
