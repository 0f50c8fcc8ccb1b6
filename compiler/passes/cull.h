// Ghost culling: estimate how much light each ghost puts on the sensor (transmittance × the part
// of its footprint that lands on the sensor) and drop the ghosts below the scene's threshold.
#pragma once

#include "compiler/poly/poly_system.h"
#include "frontend/lens_system.h"

#include <string>
#include <vector>

namespace polyc::passes {

// For light from the axial direction filling the entrance pupil:
//   transmittance  T of the axial ray (the polynomial's constant term: exact at every degree),
//   footprint      area the pupil maps to on the sensor to first order, π |det ∂(x,y)/∂(u_x,u_y)|
//                  (mm²; 0 for a ghost focused to a point),
//   on_sensor      min(1, sensor area / footprint): the part of the spread light that lands,
//   energy         transmittance × on_sensor: the fraction of the light entering the pupil that
//                  reaches the sensor by this path (the image path: about its T),
//   intensity      transmittance × pupil area / footprint (relative brightness; inf when focused).
struct GhostEnergy {
  std::string name;
  double transmittance = 0, footprint_mm2 = 0, on_sensor = 1, energy = 0, intensity = 0;
};

// Needs the outputs "x", "y", "T" and inputs "x", "y" (throws std::invalid_argument otherwise).
GhostEnergy estimate_energy(const poly::PolySystem& system, const Sensor& sensor);

struct CullResult {
  std::vector<size_t> kept;           // indices of the systems kept, in order
  std::vector<GhostEnergy> dropped;   // the ghosts below the threshold, with their estimates
  std::vector<GhostEnergy> estimates; // every ghost, in input order
};

// Systems that are not ghost paths (the image path) are always kept.
// threshold <= 0 keeps everything (the estimates are still made when T is present).
CullResult cull_ghosts(const std::vector<poly::PolySystem>& systems, const Sensor& sensor, double threshold);

} // namespace polyc::passes
