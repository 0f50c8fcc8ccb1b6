// Energy estimate of ghost paths from their polynomials, and culling by threshold.
#include "compiler/passes/cull.h"

#include "polyc/polyc.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace polyc::passes {
namespace {

int output_index(const poly::PolySystem& s, const std::string& name) {
  for (size_t k = 0; k < s.outputs.size(); ++k)
    if (s.outputs[k].name == name) return int(k);
  return -1;
}

int input_index(const poly::PolySystem& s, const std::string& name) {
  for (size_t k = 0; k < s.inputs.size(); ++k)
    if (s.inputs[k].name == name) return int(k);
  return -1;
}

// Coefficient of the linear term in input v.
double linear(const poly::Output& o, int v) {
  for (const poly::Term& t : o.terms) {
    int d = 0;
    for (auto e : t.exponents) d += e;
    if (d == 1 && t.exponents[size_t(v)] == 1) return t.coefficient;
  }
  return 0.0;
}

} // namespace

GhostEnergy estimate_energy(const poly::PolySystem& s, const Sensor& sensor) {
  const int ox = output_index(s, POLYC_OUTPUT_X), oy = output_index(s, POLYC_OUTPUT_Y),
            ot = output_index(s, POLYC_OUTPUT_T);
  const int ix = input_index(s, POLYC_INPUT_X), iy = input_index(s, POLYC_INPUT_Y);
  if (ox < 0 || oy < 0 || ot < 0 || ix < 0 || iy < 0)
    throw std::invalid_argument("energy estimate of " + s.name + " needs outputs x, y, T and inputs x, y");
  GhostEnergy g;
  g.name = s.name;
  // T of the axial ray: the constant term, exact (no truncation error), the same at every
  // degree. (A mean over the pupil would weigh in the rim, where ghost polynomials of strongly
  // fanning paths extrapolate badly.)
  for (const poly::Term& t : s.outputs[size_t(ot)].terms) {
    int d = 0;
    for (auto e : t.exponents) d += e;
    if (d == 0) g.transmittance = std::max(0.0, t.coefficient);
  }
  const double a = linear(s.outputs[size_t(ox)], ix), b = linear(s.outputs[size_t(ox)], iy);
  const double c = linear(s.outputs[size_t(oy)], ix), d = linear(s.outputs[size_t(oy)], iy);
  g.footprint_mm2 = std::numbers::pi * std::abs(a * d - b * c);
  const double sensor_area = sensor.width * sensor.height;
  g.on_sensor = g.footprint_mm2 > sensor_area ? sensor_area / g.footprint_mm2 : 1.0;
  g.energy = g.transmittance * g.on_sensor;
  const double pupil_area = std::numbers::pi * s.inputs[size_t(ix)].scale * s.inputs[size_t(iy)].scale;
  g.intensity = g.footprint_mm2 > 0 ? g.transmittance * pupil_area / g.footprint_mm2
                                    : std::numeric_limits<double>::infinity();
  return g;
}

CullResult cull_ghosts(const std::vector<poly::PolySystem>& systems, const Sensor& sensor, double threshold) {
  CullResult r;
  for (size_t k = 0; k < systems.size(); ++k) {
    const poly::PolySystem& s = systems[k];
    const bool ghost = names::is_ghost_path(s.name);
    if (!ghost || output_index(s, POLYC_OUTPUT_T) < 0) {
      if (ghost && threshold > 0)
        throw std::invalid_argument("ghost culling needs the transmittance output T of " + s.name);
      r.kept.push_back(k);
      continue;
    }
    const GhostEnergy g = estimate_energy(s, sensor);
    r.estimates.push_back(g);
    if (threshold > 0 && g.energy < threshold) r.dropped.push_back(g);
    else r.kept.push_back(k);
  }
  return r;
}

} // namespace polyc::passes
