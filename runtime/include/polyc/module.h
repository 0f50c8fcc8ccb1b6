// polyc::runtime::Module: one C++ interface over a polyc module, whether it was dlopen'ed from a
// polyc-built shared object or compiled in memory by the JIT (which hands over its descriptor).
#pragma once
#include "polyc/polyc.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace polyc::runtime {

// Opening or checking a module failed; the message names the file and what to do.
struct ModuleError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The measured error a path of a module carries (polyc_path.method, max_error, rms_error,
// error_rays): sensor position against the exact tracer, mm.
struct PathAccuracy {
  std::string_view method;                   // "taylor", "lsq", "minimax"
  double max_error = -1.0, rms_error = -1.0; // < 0: not measured
  std::uint64_t rays = 0;                    // 0: not measured
  bool measured() const { return rays > 0 && max_error >= 0.0; }
};

inline PathAccuracy accuracy(const polyc_path& p) {
  return {p.method ? std::string_view(p.method) : std::string_view("taylor"), p.max_error, p.rms_error, p.error_rays};
}

class Module {
public:
  // dlopen a polyc-built shared object and check its ABI version.
  static Module open(const std::string& path);
  // Wrap a descriptor whose code lives elsewhere (the JIT); `owner` keeps that code alive for
  // as long as any copy of this Module exists. `origin` names it in error messages.
  static Module adopt(const polyc_module* info, std::shared_ptr<void> owner, std::string origin);

  Module() = default;
  explicit operator bool() const { return info_ != nullptr; }

  const polyc_module& info() const { return *info_; }
  const std::string& origin() const { return origin_; }
  polyc_scalar scalar() const { return static_cast<polyc_scalar>(info_->scalar); }
  std::span<const polyc_path> paths() const { return {info_->paths, info_->num_paths}; }
  std::span<const polyc_kernel> kernels() const { return {info_->kernels, info_->num_kernels}; }
  const polyc_kernel& kernel_of(const polyc_path& p) const { return info_->kernels[p.kernel]; }

  // The path called `name`, or nullptr.
  const polyc_path* find(std::string_view name) const;
  // The path called `name`; throws ModuleError listing a few known names when absent.
  const polyc_path& path(std::string_view name) const;

  // Evaluate `path` on `count` rays (structure of arrays, physical units). T must match scalar().
  // Const and stateless: any number of threads may call it at once.
  void eval(const polyc_path& path, const float* const* inputs, float* const* outputs, std::size_t count) const;
  void eval(const polyc_path& path, const double* const* inputs, double* const* outputs, std::size_t count) const;

  // Several paths on the same rays: outputs[j * num_outputs + o] receives output o of paths[j]
  // (indices into paths()). Paths of one kernel with the same input scaling run together
  // through polyc_kernel.eval_paths (each monomial computed once per ray for all of them); the
  // others one by one. Pointer arrays as for eval, in the module's scalar type.
  void eval_paths(std::span<const std::uint32_t> paths, const void* const* inputs, void* const* outputs,
                  std::size_t count) const;

  // The same, with the rays split into contiguous blocks over `threads` threads (0: all cores).
  void eval_parallel(const polyc_path& path, const void* const* inputs, void* const* outputs, std::size_t count,
                     unsigned threads = 0) const;

private:
  void check_scalar(polyc_scalar wanted) const;
  std::shared_ptr<void> owner_;
  const polyc_module* info_ = nullptr;
  std::string origin_;
};

} // namespace polyc::runtime
