// Error of a PolySystem over a sample set.
#include "compiler/fit/accuracy.h"

#include "polyc/polyc.h"

#include <cmath>
#include <stdexcept>

namespace polyc::fit {

const OutputError* Accuracy::find(const std::string& name) const {
  for (const OutputError& e : outputs)
    if (e.name == name) return &e;
  return nullptr;
}

poly::Accuracy path_accuracy(const Accuracy& measured, std::string method) {
  poly::Accuracy a;
  a.method = std::move(method);
  if (measured.has_position && measured.samples > 0) {
    a.max_error = measured.position_max;
    a.rms_error = measured.position_rms;
    a.rays = measured.samples;
  }
  return a;
}

Accuracy measure(const poly::PolySystem& system, const SampleSet& samples) {
  std::vector<std::string> inputs, outputs;
  for (const auto& v : system.inputs) inputs.push_back(v.name);
  for (const auto& o : system.outputs) outputs.push_back(o.name);
  return measure([&](const double* in, double* out) { poly::evaluate(system, in, out); }, inputs, outputs, samples);
}

Accuracy measure(const std::function<void(const double*, double*)>& evaluate, const std::vector<std::string>& inputs,
                 const std::vector<std::string>& outputs, const SampleSet& samples) {
  const std::size_t V = inputs.size();
  if (samples.input_names.size() != V)
    throw std::invalid_argument("fit: samples have " + std::to_string(samples.input_names.size()) +
                                " inputs, the system has " + std::to_string(V));
  for (std::size_t v = 0; v < V; ++v)
    if (samples.input_names[v] != inputs[v])
      throw std::invalid_argument("fit: sample input " + std::to_string(v) + " is '" + samples.input_names[v] +
                                  "', the system's is '" + inputs[v] + "'");
  Accuracy acc;
  acc.samples = samples.size();
  std::vector<int> column(outputs.size(), -1);
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    column[k] = samples.output_index(outputs[k]);
    if (column[k] >= 0) acc.outputs.push_back({outputs[k], 0, 0, 0});
  }
  int ox = -1, oy = -1;
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    if (outputs[k] == POLYC_OUTPUT_X && column[k] >= 0) ox = int(k);
    if (outputs[k] == POLYC_OUTPUT_Y && column[k] >= 0) oy = int(k);
  }
  acc.has_position = ox >= 0 && oy >= 0;
  std::vector<double> out(outputs.size()), sum2(acc.outputs.size(), 0.0);
  double pos2 = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    evaluate(samples.input(i), out.data());
    const double* exact = samples.value(i);
    std::size_t slot = 0;
    for (std::size_t k = 0; k < outputs.size(); ++k) {
      if (column[k] < 0) continue;
      double e = std::abs(out[k] - exact[column[k]]);
      if (!std::isfinite(e)) e = HUGE_VAL; // a non-finite evaluation is the worst possible error
      OutputError& oe = acc.outputs[slot];
      if (e > oe.max_abs) {
        oe.max_abs = e;
        oe.worst_sample = i;
      }
      sum2[slot] += e * e;
      ++slot;
    }
    if (acc.has_position) {
      const double p = std::hypot(out[ox] - exact[column[ox]], out[oy] - exact[column[oy]]);
      acc.position_max = std::max(acc.position_max, std::isfinite(p) ? p : HUGE_VAL);
      pos2 += p * p;
    }
  }
  if (acc.samples) {
    for (std::size_t s = 0; s < acc.outputs.size(); ++s) acc.outputs[s].rms = std::sqrt(sum2[s] / acc.samples);
    acc.position_rms = std::sqrt(pos2 / acc.samples);
  }
  return acc;
}

} // namespace polyc::fit
