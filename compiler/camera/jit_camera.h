// The camera polynomial compiled to vector machine code in memory (the codegen's JIT, float or
// double): batches of samples in, rays, weights and statuses out.
#pragma once
#include "compiler/camera/camera.h"
#include "compiler/codegen/codegen.h"
#include "polyc/module.h"

namespace polyc::camera {

class JitCamera {
public:
  JitCamera(const CameraPolynomial& camera, codegen::Precision precision = codegen::Precision::f32);

  const CameraPolynomial& camera() const { return camera_; }
  const runtime::Module& module() const { return module_; }
  const polyc_path& path() const { return *path_; }

  // Structure of arrays in the module's scalar type: inputs x_sensor, y_sensor, u, v[, lambda],
  // outputs in CameraPolynomial::system order. The raw kernel call.
  template <class T> void eval(const T* const* inputs, T* const* outputs, std::size_t count) const {
    module_.eval(*path_, inputs, outputs, count);
  }
  // Convenience: samples in, CameraRays out (statuses as evaluate_polynomial).
  void evaluate(std::span<const CameraSample> samples, std::span<CameraRay> rays) const;

private:
  CameraPolynomial camera_;
  runtime::Module module_;
  const polyc_path* path_ = nullptr;
  codegen::Precision precision_;
};

} // namespace polyc::camera
