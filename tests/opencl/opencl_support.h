// Helpers of the OpenCL tests: the shared executor (or a clear skip when no OpenCL platform
// exists), running a program and the CPU JIT on the same rays, float ulp distances.
#pragma once
#include "compiler/codegen/codegen.h"
#include "compiler/codegen/opencl/opencl.h"
#include "polyc/module.h"
#include "runtime/opencl/executor.h"

#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <vector>

namespace polyc::testing {

// The executor every test shares (one context, so PoCL builds each program once per process).
// nullptr, after a WARN saying why, only when the ICD loader finds no OpenCL platform; any other
// OpenCL failure is an error.
inline runtime::opencl::Executor* executor_or_skip() {
  static std::unique_ptr<runtime::opencl::Executor> executor;
  static bool no_platform = false;
  static std::string reason;
  if (!executor && !no_platform) {
    // PoCL's kernel cache under the build tree, before the ICD loader initializes PoCL.
    setenv("POCL_CACHE_DIR", POLYC_TEST_POCL_CACHE, 0);
    try {
      executor = std::make_unique<runtime::opencl::Executor>();
    } catch (const runtime::opencl::NoPlatformError& e) {
      no_platform = true;
      reason = e.what();
    }
  }
  if (no_platform) WARN("SKIPPED: no OpenCL platform exists on this machine: " << reason);
  return executor.get();
}

// Host arrays for a program or the JIT: rays converted to T, outputs of `rows` rows.
template <class T> struct Batch {
  std::vector<std::vector<T>> in, out;
  std::vector<const void*> in_ptr;
  std::vector<void*> out_ptr;

  Batch(const std::vector<std::vector<double>>& rays, std::size_t rows) {
    const std::size_t n = rays.empty() ? 0 : rays[0].size();
    for (const auto& v : rays) in.emplace_back(v.begin(), v.end());
    out.assign(rows, std::vector<T>(n, T(-7777)));
    for (auto& v : in) in_ptr.push_back(v.data());
    for (auto& v : out) out_ptr.push_back(v.data());
  }
};

// Outputs of one path of a JIT module.
template <class T>
std::vector<std::vector<T>> jit_outputs(const runtime::Module& m, std::size_t path,
                                        const std::vector<std::vector<double>>& rays) {
  const polyc_path& p = m.paths()[path];
  Batch<T> b(rays, p.num_outputs);
  const std::size_t n = rays.empty() ? 0 : rays[0].size();
  m.eval(p, reinterpret_cast<const T* const*>(b.in_ptr.data()), reinterpret_cast<T* const*>(b.out_ptr.data()), n);
  return b.out;
}

// Outputs of one path of an OpenCL program.
template <class T>
std::vector<std::vector<T>> device_outputs(runtime::opencl::Program& program, std::uint32_t path,
                                           const std::vector<std::vector<double>>& rays) {
  const auto& image = program.image();
  Batch<T> b(rays, image.kernels[image.paths[path].kernel].num_outputs);
  program.eval(path, b.in_ptr.data(), b.out_ptr.data(), rays.empty() ? 0 : rays[0].size());
  return b.out;
}

// Distance in units in the last place between two floats (0: identical bits), treating +0
// and -0 as equal; infinite when either is NaN.
inline double ulp_distance(float a, float b) {
  if (std::isnan(a) || std::isnan(b)) return INFINITY;
  auto key = [](float f) {
    auto bits = static_cast<std::int64_t>(std::bit_cast<std::int32_t>(f));
    return bits < 0 ? -(bits & 0x7fffffff) : bits;
  };
  return static_cast<double>(std::llabs(key(a) - key(b)));
}

struct Difference {
  double worst_ulps = 0;     // float ulps between the two results
  double worst_relative = 0; // |a - b| / max(|a|, |b|, tiny) (double runs)
  std::size_t compared = 0;
};

template <class T> Difference difference(const std::vector<std::vector<T>>& a, const std::vector<std::vector<T>>& b) {
  Difference d;
  for (std::size_t o = 0; o < a.size(); ++o)
    for (std::size_t r = 0; r < a[o].size(); ++r) {
      const double x = a[o][r], y = b[o][r];
      if constexpr (sizeof(T) == 4) d.worst_ulps = std::max(d.worst_ulps, ulp_distance(a[o][r], b[o][r]));
      const double scale = std::max({std::fabs(x), std::fabs(y), 1e-300});
      d.worst_relative = std::max(d.worst_relative, std::isnan(x - y) ? INFINITY : std::fabs(x - y) / scale);
      ++d.compared;
    }
  return d;
}

} // namespace polyc::testing
