// Interpreted PolySystems: poly::evaluate per ray, outputs routed by the path's binding.
#include "tools/polyflare/poly_system_evaluator.h"

#include <algorithm>

namespace polyc::flare::tool {

PolySystemEvaluator::PolySystemEvaluator(std::vector<poly::PolySystem> systems,
                                         std::map<std::string, double> fixed_inputs) {
  for (poly::PolySystem& s : systems) {
    std::vector<PathBinding::Input> inputs;
    for (const poly::Variable& v : s.inputs) inputs.push_back({v.name, v.offset, v.scale});
    std::vector<std::string> outputs;
    for (const poly::Output& o : s.outputs) outputs.push_back(o.name);
    PathBinding binding = PathBinding::bind(s.name, inputs, outputs, fixed_inputs);
    paths_.push_back({std::move(s), std::move(binding)});
  }
}

void PolySystemEvaluator::evaluate(std::size_t index, const RayBatch& rays, const PathOutputs& out) const {
  const Compiled& c = paths_[index];
  const PathBinding& b = c.binding;
  const std::size_t n = rays.count;
  thread_local std::vector<float> scratch;
  scratch.resize(b.outputs * n);
  const std::vector<float*> o = b.route(out, scratch.data(), n);
  thread_local std::vector<float> field; // the direction in the path's field coordinates
  const std::array<const float*, 5> source = b.ray_components(rays, field);
  std::vector<double> in(c.system.inputs.size()), res(c.system.outputs.size());
  for (std::size_t r = 0; r < n; ++r) {
    const float ray[5] = {source[0][r], source[1][r], source[2][r], source[3][r], source[4] ? source[4][r] : 550.0f};
    for (std::size_t k = 0; k < in.size(); ++k)
      in[k] = b.input_source[k] >= 0 ? ray[b.input_source[k]] : b.input_fixed[k];
    poly::evaluate(c.system, in.data(), res.data());
    for (std::size_t k = 0; k < res.size(); ++k) o[k][r] = static_cast<float>(res[k]);
  }
  b.finish(out, n);
}

std::string PolySystemEvaluator::describe() const {
  int degree = 0;
  for (const Compiled& c : paths_) degree = std::max(degree, c.system.degree);
  return "interpreted polynomials, degree " + std::to_string(degree);
}

} // namespace polyc::flare::tool
