// Module.system and Camera.system share this export of a PolySystem (system.h).
#include "system.h"

#include "arrays.h"

#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cstdint>
#include <string>
#include <vector>

namespace polyc::python {

nb::dict system_arrays(const poly::PolySystem& s) {
  const std::size_t ni = s.inputs.size();
  std::vector<std::string> inputs, outputs;
  std::vector<double> offset, scale, coefficients;
  std::vector<std::uint8_t> exponents;
  std::vector<std::int32_t> output, begin = {0};
  for (const poly::Variable& v : s.inputs) {
    inputs.push_back(v.name);
    offset.push_back(v.offset);
    scale.push_back(v.scale);
  }
  for (std::size_t o = 0; o < s.outputs.size(); ++o) {
    outputs.push_back(s.outputs[o].name);
    for (const poly::Term& t : s.outputs[o].terms) {
      coefficients.push_back(t.coefficient);
      output.push_back(std::int32_t(o));
      exponents.insert(exponents.end(), t.exponents.begin(), t.exponents.begin() + std::ptrdiff_t(ni));
    }
    begin.push_back(std::int32_t(coefficients.size()));
  }
  const std::size_t terms = coefficients.size();
  nb::dict d;
  d["name"] = s.name;
  d["degree"] = s.degree;
  d["method"] = s.accuracy.method;
  d["inputs"] = inputs;
  d["outputs"] = outputs;
  d["offset"] = to_numpy(std::move(offset));
  d["scale"] = to_numpy(std::move(scale));
  d["exponents"] = to_numpy(std::move(exponents), {terms, ni});
  d["coefficients"] = to_numpy(std::move(coefficients));
  d["output"] = to_numpy(std::move(output));
  d["output_begin"] = to_numpy(std::move(begin));
  return d;
}

} // namespace polyc::python
