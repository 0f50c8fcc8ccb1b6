// Binding module paths to the renderer's batches: input pointer tables in the path's own order,
// output pointers straight into the renderer's arrays, scratch for outputs it does not read.
#include "runtime/flare/module_evaluator.h"

#include <algorithm>
#include <stdexcept>

namespace polyc::flare {

ModuleEvaluator::ModuleEvaluator(runtime::Module module, const std::vector<std::string>& names,
                                 std::map<std::string, double> fixed_inputs)
    : module_(std::move(module)) {
  if (!module_) throw std::invalid_argument("no module to render with");
  if (module_.scalar() != POLYC_FLOAT32)
    throw std::invalid_argument(module_.origin() + ": the flare renderer needs a float module (compile with f32)");
  std::vector<const polyc_path*> chosen;
  if (names.empty())
    for (const polyc_path& p : module_.paths()) chosen.push_back(&p);
  else
    for (const std::string& n : names) chosen.push_back(&module_.path(n));
  for (const polyc_path* p : chosen) {
    std::vector<PathBinding::Input> inputs;
    for (std::uint32_t i = 0; i < p->num_inputs; ++i)
      inputs.push_back({p->inputs[i].name, p->inputs[i].offset, p->inputs[i].scale});
    std::vector<std::string> outputs(p->output_names, p->output_names + p->num_outputs);
    paths_.push_back({p, PathBinding::bind(p->name, inputs, outputs, fixed_inputs)});
  }
}

void ModuleEvaluator::evaluate(std::size_t index, const RayBatch& rays, const PathOutputs& out) const {
  const PathBinding& b = paths_[index].binding;
  const std::size_t n = rays.count;
  // Per-thread scratch for fixed inputs and for outputs the renderer does not read.
  thread_local std::vector<float> scratch;
  const std::size_t fixed = std::count(b.input_source.begin(), b.input_source.end(), -1);
  scratch.resize((fixed + b.outputs) * n);
  float* fixed_space = scratch.data() + b.outputs * n;
  thread_local std::vector<float> field; // the direction in the path's field coordinates
  const std::array<const float*, 5> ray_inputs = b.ray_components(rays, field);
  std::vector<const float*> in(b.input_source.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (b.input_source[i] >= 0) {
      in[i] = ray_inputs[b.input_source[i]];
    } else {
      std::fill(fixed_space, fixed_space + n, static_cast<float>(b.input_fixed[i]));
      in[i] = fixed_space;
      fixed_space += n;
    }
  }
  const std::vector<float*> o = b.route(out, scratch.data(), n);
  module_.eval(*paths_[index].path, in.data(), o.data(), n);
  b.finish(out, n);
}

std::string ModuleEvaluator::describe() const {
  std::uint32_t degree = 0;
  for (const Bound& b : paths_) degree = std::max(degree, b.path->degree);
  // The target string lists every CPU feature: keep its first word (the CPU name).
  std::string cpu = module_.info().target ? module_.info().target : "";
  cpu = cpu.substr(0, cpu.find(' '));
  return std::string("compiled polynomials (") + module_.info().producer + ", " + cpu + ", " +
         std::to_string(module_.info().vector_width) + " lanes), degree " + std::to_string(degree);
}

} // namespace polyc::flare
