// One exact trace per ray; outputs in the order paths::output_names gives them.
#include "tools/polyflare/exact_evaluator.h"

#include "compiler/optics/field_map.h"

#include <algorithm>
#include <cmath>

namespace polyc::flare::tool {

ExactPathEvaluator::ExactPathEvaluator(const std::vector<paths::LightPath>& paths, const paths::ExpansionSetup& setup)
    : paths_(paths), setup_(setup) {
  for (const paths::LightPath& p : paths) {
    PathInfo info;
    info.name = p.path.name;
    if (p.ghost) info.ghost_i = p.second + 1, info.ghost_j = p.first + 1;
    info.stop_passes = setup.stop_passes ? std::min(p.stop_passes, kMaxStopPasses) : 0;
    info.uses_wavelength = setup.layout.lambda >= 0;
    info_.push_back(info);
  }
  const poly::Variable& x = setup.inputs[std::size_t(setup.layout.x)];
  const poly::Variable& y = setup.inputs[std::size_t(setup.layout.y)];
  disc_ = {x.offset, y.offset, std::max(std::abs(x.scale), std::abs(y.scale))};
}

void ExactPathEvaluator::evaluate(std::size_t index, const RayBatch& rays, const PathOutputs& out) const {
  const paths::LightPath& path = paths_[index];
  const paths::VariableLayout& l = setup_.layout;
  const int passes = info_[index].stop_passes;
  const std::size_t t_index = 2 + (setup_.sensor_direction ? 2 : 0) +
                              (setup_.stop_passes ? 2 * std::size_t(path.stop_passes) : 0);
  const std::size_t stop_base = 2 + (setup_.sensor_direction ? 2 : 0);
  std::vector<double> in(std::size_t(l.count), 0.0);
  if (l.zoom >= 0) in[std::size_t(l.zoom)] = setup_.inputs[std::size_t(l.zoom)].offset;
  for (std::size_t r = 0; r < rays.count; ++r) {
    in[std::size_t(l.x)] = rays.x[r];
    in[std::size_t(l.y)] = rays.y[r];
    // The setup's direction inputs (exact_outputs reads them in its field map, if any).
    optics::field_of_direction(setup_.plane.field_map, rays.dx[r], rays.dy[r], in[std::size_t(l.dx)],
                               in[std::size_t(l.dy)]);
    if (l.lambda >= 0) in[std::size_t(l.lambda)] = rays.lambda_nm[r];
    const paths::ExactOutputs e = paths::exact_outputs(path, setup_, in.data());
    if (!e.status.ok()) {
      out.valid[r] = 0;
      out.sensor_x[r] = out.sensor_y[r] = out.transmittance[r] = 0.0f;
      for (int s = 0; s < passes; ++s) out.stop_x[s][r] = out.stop_y[s][r] = 0.0f;
      continue;
    }
    out.sensor_x[r] = static_cast<float>(e.values[0]);
    out.sensor_y[r] = static_cast<float>(e.values[1]);
    out.transmittance[r] = setup_.transmittance ? static_cast<float>(e.values[t_index]) : 1.0f;
    for (int s = 0; s < passes; ++s) {
      out.stop_x[s][r] = static_cast<float>(e.values[stop_base + 2 * std::size_t(s)]);
      out.stop_y[s][r] = static_cast<float>(e.values[stop_base + 2 * std::size_t(s) + 1]);
    }
    out.valid[r] = std::isfinite(out.sensor_x[r]) && std::isfinite(out.sensor_y[r]) ? 1 : 0;
  }
}

} // namespace polyc::flare::tool
