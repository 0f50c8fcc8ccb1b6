// NumPy arrays across the binding: fresh arrays that own their memory (returned without a copy),
// and the checks on arrays handed in (1-D, contiguous, the dtype the kernel reads).
#pragma once
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <cstddef>
#include <string>
#include <vector>

namespace polyc::python {

namespace nb = nanobind;

// Any 1-D C-contiguous CPU array; the dtype is checked where it is read.
using AnyArray = nb::ndarray<nb::c_contig, nb::device::cpu, nb::ndim<1>>;
template <class T> using NumpyArray = nb::ndarray<nb::numpy, T>;

// A NumPy array over `values` (moved onto the heap, freed with the array).
template <class T> NumpyArray<T> to_numpy(std::vector<T>&& values, std::vector<std::size_t> shape = {}) {
  auto* owned = new std::vector<T>(std::move(values));
  nb::capsule owner(owned, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  if (shape.empty()) shape = {owned->size()};
  return NumpyArray<T>(owned->data(), shape.size(), shape.data(), owner);
}

// The data of `a` as T, or TypeError naming the argument and both dtypes.
template <class T> const T* data_as(const AnyArray& a, const std::string& name);

// TypeError / ValueError with the argument's name when `a` is not n elements long.
void check_length(const AnyArray& a, std::size_t n, const std::string& name);

} // namespace polyc::python
