// Relabelling sampled rays by their position on the aperture stop.
#include "compiler/fit/stop_plane.h"

#include "compiler/fit/householder.h"
#include "polyc/polyc.h"

#include <string>

namespace polyc::fit {

SampleSet at_stop_plane(const SampleSet& s) {
  const int sx = s.output_index(names::stop_output(1, 'x')), sy = s.output_index(names::stop_output(1, 'y'));
  if (sx < 0 || sy < 0 || s.input_names.size() < 2)
    throw FitError("fit: the stop plane needs the rays' stop positions (outputs stop1_x, stop1_y): build the path "
                   "with its stop passes (no --no-stop-passes)");
  SampleSet out;
  out.input_names = s.input_names;
  out.input_names[0] = POLYC_INPUT_STOP_X;
  out.input_names[1] = POLYC_INPUT_STOP_Y;
  out.output_names = s.output_names;
  out.inputs = s.inputs;
  out.values = s.values;
  const std::size_t V = s.input_names.size();
  for (std::size_t i = 0; i < s.size(); ++i) {
    out.inputs[i * V] = s.value(i)[sx];
    out.inputs[i * V + 1] = s.value(i)[sy];
  }
  return out;
}

poly::PolySystem stop_plane_model(const poly::PolySystem& entrance, double stop_radius) {
  poly::PolySystem m = entrance;
  m.inputs.at(0) = {POLYC_INPUT_STOP_X, 0.0, stop_radius};
  m.inputs.at(1) = {POLYC_INPUT_STOP_Y, 0.0, stop_radius};
  for (auto& o : m.outputs) o.terms.clear();
  return m;
}

} // namespace polyc::fit
