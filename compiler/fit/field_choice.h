// Choosing a path's direction coordinates by measurement (`--field-map auto`): the image path
// fitted in each field map (cosines, equidistant, stereographic, equisolid) on a small ray set,
// the map with the smallest maximum sensor-position error kept. Deterministic for the seed.
#pragma once
#include "compiler/fit/path_fit.h"
#include "frontend/lens_system.h"

#include <string>
#include <vector>

namespace polyc::fit {

struct FieldMapTrial {
  std::string map;
  bool ok = false;
  double max_error = 0, rms_error = 0; // mm, |(Δx, Δy)| on the trial's test rays
  std::string note;                    // why the trial failed
};

struct FieldMapChoice {
  std::string map = "cosines";
  std::vector<FieldMapTrial> trials; // in the order tried
};

// Rays and fit for the trials: `options` (seed, domain, threads, norm) with training and test
// rays set to `rays` (minimax: a pool of 5×, 3 exchange rounds); only x and y are fitted.
FieldMapChoice choose_field_map(const LensSystem& lens, const Scene& scene, int degree, PathFitOptions options,
                                std::size_t rays = 3000);

// "field map auto (degree 7, 3000 rays): stereographic (cosines 61.2 um, ...)" for the notes.
std::string describe(const FieldMapChoice& choice, int degree, std::size_t rays);

} // namespace polyc::fit
