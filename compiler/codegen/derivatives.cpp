// Term-wise differentiation of sparse polynomials, with the chain rule through input scaling.
#include "compiler/codegen/derivatives.h"

#include "compiler/codegen/codegen.h"

#include <algorithm>

namespace polyc::codegen {

poly::Output derivative(const poly::Output& output, const poly::PolySystem& system, int input) {
  poly::Output d;
  const double inv_scale = 1.0 / system.inputs[input].scale;
  for (const poly::Term& t : output.terms) {
    if (t.exponents[input] == 0) continue;
    poly::Term dt = t;
    dt.coefficient = t.coefficient * t.exponents[input] * inv_scale;
    --dt.exponents[input];
    d.terms.push_back(dt);
  }
  return d;
}

namespace {
int index_of(const std::vector<std::string>& names, const std::string& name, const char* what,
             const poly::PolySystem& s) {
  auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) {
    std::string known;
    for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
    throw CodegenError("path '" + s.name + "' has no " + what + " '" + name + "' (it has " + known + ")");
  }
  return static_cast<int>(it - names.begin());
}
} // namespace

poly::PolySystem with_derivatives(const poly::PolySystem& system, const std::vector<std::string>& outputs,
                                  const std::vector<std::string>& inputs, int order) {
  if (order < 1 || order > 2)
    throw CodegenError("derivative order " + std::to_string(order) + " is not supported (1 or 2)");
  std::vector<std::string> in_names, out_names;
  for (const auto& v : system.inputs) in_names.push_back(v.name);
  for (const auto& o : system.outputs) out_names.push_back(o.name);
  std::vector<int> outs, ins;
  for (const std::string& o : outputs) outs.push_back(index_of(out_names, o, "output", system));
  for (const std::string& i : inputs) ins.push_back(index_of(in_names, i, "input", system));
  if (outs.empty())
    for (std::size_t o = 0; o < system.outputs.size(); ++o) outs.push_back(static_cast<int>(o));
  if (ins.empty())
    for (std::size_t i = 0; i < system.inputs.size(); ++i) ins.push_back(static_cast<int>(i));

  poly::PolySystem result = system;
  for (int o : outs)
    for (int i : ins) {
      poly::Output d = derivative(system.outputs[o], system, i);
      d.name = "d(" + out_names[o] + ")/d(" + in_names[i] + ")";
      result.outputs.push_back(d);
    }
  if (order == 2)
    for (int o : outs)
      for (std::size_t a = 0; a < ins.size(); ++a)
        for (std::size_t b = a; b < ins.size(); ++b) {
          poly::Output d = derivative(derivative(system.outputs[o], system, ins[a]), system, ins[b]);
          d.name = "d2(" + out_names[o] + ")/d(" + in_names[ins[a]] + ")d(" + in_names[ins[b]] + ")";
          result.outputs.push_back(d);
        }
  return result;
}

} // namespace polyc::codegen
