// OpenCL program paths on the renderer's batches: one launch per batch, outputs routed by the
// path's binding.
#include "tools/polyflare/opencl_evaluator.h"

#include "compiler/codegen/opencl/opencl.h"
#include "runtime/flare/path_binding.h"
#include "runtime/opencl/executor.h"


namespace polyc::flare::tool {

namespace ocl = runtime::opencl;

struct OpenClEvaluator::State {
  std::unique_ptr<ocl::Executor> executor;
  std::shared_ptr<ocl::Program> program;
  ocl::BuildTimes times;
  struct Bound {
    std::uint32_t image_path = 0;
    PathBinding binding;
  };
  std::vector<Bound> paths;
};

OpenClEvaluator::OpenClEvaluator(const std::vector<poly::PolySystem>& systems, const std::string& device)
    : state_(std::make_unique<State>()) {
  ocl::ExecutorOptions eo;
  eo.device = device;
  state_->executor = std::make_unique<ocl::Executor>(eo);
  codegen::opencl::DeviceOptions d;
  d.format = ocl::preferred_format(state_->executor->device());
  d.precision = codegen::Precision::f32;
  const ocl::ProgramImage image = codegen::opencl::compile_device_code(systems, d);
  state_->program = state_->executor->build(image, &state_->times);
  for (std::size_t k = 0; k < image.paths.size(); ++k) {
    const ocl::PathImage& p = image.paths[k];
    std::vector<PathBinding::Input> inputs;
    for (std::size_t i = 0; i < p.input_names.size(); ++i)
      inputs.push_back({p.input_names[i], p.input_offsets[i], p.input_scales[i]});
    // No fixed inputs: the device program's inputs are all ray variables.
    state_->paths.push_back({static_cast<std::uint32_t>(k), PathBinding::bind(p.name, inputs, p.output_names)});
  }
}

OpenClEvaluator::~OpenClEvaluator() = default;

std::size_t OpenClEvaluator::path_count() const { return state_->paths.size(); }
const PathInfo& OpenClEvaluator::path(std::size_t i) const { return state_->paths[i].binding.info; }
EntranceDisc OpenClEvaluator::entrance(std::size_t i) const { return state_->paths[i].binding.disc; }
std::string OpenClEvaluator::describe_path(std::size_t i) const { return to_text(state_->paths[i].binding); }
double OpenClEvaluator::build_seconds() const { return state_->times.total; }

void OpenClEvaluator::evaluate(std::size_t index, const RayBatch& rays, const PathOutputs& out) const {
  const State::Bound& bound = state_->paths[index];
  const PathBinding& b = bound.binding;
  const std::size_t n = rays.count;
  thread_local std::vector<float> field; // the direction in the path's field coordinates
  const std::array<const float*, 5> ray_inputs = b.ray_components(rays, field);
  std::vector<const void*> in;
  for (int v : b.input_source) in.push_back(ray_inputs[v]);
  thread_local std::vector<float> scratch;
  scratch.resize(b.outputs * n);
  const std::vector<float*> routed = b.route(out, scratch.data(), n);
  std::vector<void*> o(routed.begin(), routed.end());
  state_->program->eval(bound.image_path, in.data(), o.data(), n);
  b.finish(out, n);
}

std::string OpenClEvaluator::describe() const {
  const ocl::DeviceInfo& d = state_->executor->device();
  return "OpenCL (" + d.label() + ", " + ocl::format_name(state_->program->image().format) + ")";
}

} // namespace polyc::flare::tool
