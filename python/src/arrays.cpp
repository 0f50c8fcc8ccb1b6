// Checks on the arrays the binding reads (python/polyc/_arrays.py has already made them 1-D,
// contiguous and of the right dtype; these catch direct calls into _polyc).
#include "arrays.h"

namespace polyc::python {

namespace {
const char* dtype_name(const nb::dlpack::dtype& d) {
  if (d == nb::dtype<float>()) return "float32";
  if (d == nb::dtype<double>()) return "float64";
  return "another dtype";
}
} // namespace

template <class T> const T* data_as(const AnyArray& a, const std::string& name) {
  if (a.dtype() != nb::dtype<T>())
    throw nb::type_error(
        (name + ": expected a " + (sizeof(T) == 4 ? "float32" : "float64") + " array, got " + dtype_name(a.dtype()))
            .c_str());
  return static_cast<const T*>(a.data());
}
template const float* data_as<float>(const AnyArray&, const std::string&);
template const double* data_as<double>(const AnyArray&, const std::string&);

void check_length(const AnyArray& a, std::size_t n, const std::string& name) {
  if (a.shape(0) != n)
    throw nb::value_error((name + ": " + std::to_string(a.shape(0)) + " elements, expected " + std::to_string(n) +
                           " (every input must have the same length)")
                              .c_str());
}

} // namespace polyc::python
