// JIT evaluation of the camera path: the generic code generator on the one camera system.
#include "compiler/camera/jit_camera.h"

#include <vector>

namespace polyc::camera {

JitCamera::JitCamera(const CameraPolynomial& camera, codegen::Precision precision)
    : camera_(camera), precision_(precision) {
  codegen::Options options;
  options.precision = precision;
  options.threads = 1;
  module_ = codegen::compile_jit(std::span<const poly::PolySystem>(&camera_.system, 1), options);
  path_ = &module_.path(POLYC_PATH_CAMERA);
}

namespace {
template <class T>
void evaluate_as(const JitCamera& jit, std::span<const CameraSample> samples, std::span<CameraRay> rays) {
  const poly::PolySystem& sys = jit.camera().system;
  const std::size_t n = std::min(samples.size(), rays.size());
  const std::size_t ni = sys.inputs.size(), no = sys.outputs.size();
  std::vector<std::vector<T>> in(ni, std::vector<T>(n)), out(no, std::vector<T>(n));
  std::vector<double> physical(ni);
  for (std::size_t i = 0; i < n; ++i) {
    physical_inputs(jit.camera().geometry, samples[i], physical.data());
    for (std::size_t k = 0; k < ni; ++k) in[k][i] = T(physical[k]);
  }
  std::vector<const T*> ip;
  std::vector<T*> op;
  for (auto& v : in) ip.push_back(v.data());
  for (auto& v : out) op.push_back(v.data());
  jit.eval(ip.data(), op.data(), n);
  std::vector<double> row(no);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < no; ++k) row[k] = double(out[k][i]);
    rays[i] = ray_from_outputs(jit.camera(), samples[i], row.data());
  }
}
} // namespace

void JitCamera::evaluate(std::span<const CameraSample> samples, std::span<CameraRay> rays) const {
  if (precision_ == codegen::Precision::f64) evaluate_as<double>(*this, samples, rays);
  else evaluate_as<float>(*this, samples, rays);
}

} // namespace polyc::camera
