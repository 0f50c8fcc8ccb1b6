// Deterministic sample rays for the paths tests: points of the normalized input domain (pupil
// disk × direction disk, scaled by s towards the axis) turned into physical inputs.
#pragma once

#include "compiler/passes/degree_select.h"
#include "compiler/paths/expand.h"

#include <vector>

namespace polyc::test {

// n rays, u = s · (pupil point on the unit disk, direction point on the unit disk), extra
// variables (λ, zoom) held at `extra` (normalized). The points are the library's Halton rays
// (passes::sample_rays); the tests pin λ and zoom so that one value is checked at a time.
inline std::vector<std::vector<double>> sample_inputs(const paths::ExpansionSetup& setup, int n, double s,
                                                      double extra = 0.0) {
  std::vector<std::vector<double>> rays = passes::sample_rays(setup, n, s);
  for (int v : {setup.layout.lambda, setup.layout.zoom}) {
    if (v < 0) continue;
    const poly::Variable& in = setup.inputs[size_t(v)];
    for (std::vector<double>& p : rays) p[size_t(v)] = in.offset + in.scale * extra;
  }
  return rays;
}

} // namespace polyc::test
