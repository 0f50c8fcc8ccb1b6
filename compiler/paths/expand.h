// Taylor expansion of light paths into PolySystems: one path by a direct walk, or every path a
// scene needs at once, sharing the work paths have in common (the prefix before the first
// reflection, the suffix after the second) and running on several threads.
#pragma once

#include "compiler/paths/entrance.h"
#include "compiler/paths/light_paths.h"
#include "compiler/paths/walk.h"
#include "compiler/poly/poly_system.h"

#include <algorithm>
#include <map>
#include <string>
#include <vector>

namespace polyc::paths {

// Everything an expansion needs besides the lens: degree, variables, their normalization, which
// outputs to build. Fixed quantities (a single wavelength, a fixed zoom) are constants.
struct ExpansionSetup {
  Scene scene;
  EntrancePlane plane;
  VariableLayout layout;
  std::vector<poly::Variable> inputs;
  PathOptions path_options;
  int degree = 3;
  bool sensor_direction = false, stop_passes = true, transmittance = true, jacobian = false;
  bool reflections = false; // ghosts: T_refract and cos_r1, cos_r2 instead of T (Scene::out_reflections)
  // Validity outputs (walk.h ValidityValue: aperture<K>_<n>, radicand<K>_<n>) after T, at the
  // surfaces listed (0-based; empty: every surface).
  bool validity = false, validity_apertures = true; // WalkOptions
  std::vector<int> validity_surfaces;
  // Per path (by name): the surfaces whose validity values that path keeps (0-based; an empty
  // list: none). The walks record validity_surfaces (which must then hold them all) and each path
  // listed keeps only its own; a path not listed keeps them all. Each ghost is clipped where its
  // own rays are lost, without the outputs of every other ghost's surfaces.
  std::map<std::string, std::vector<int>> validity_by_path;
  // The validity values of `path` this setup keeps, in path order.
  template <class S>
  std::vector<ValidityValue<S>> kept_validity(const std::string& path, const std::vector<ValidityValue<S>>& v) const {
    const auto it = validity_by_path.find(path);
    if (it == validity_by_path.end()) return v;
    std::vector<ValidityValue<S>> kept;
    for (const ValidityValue<S>& x : v)
      if (std::find(it->second.begin(), it->second.end(), x.surface) != it->second.end()) kept.push_back(x);
    return kept;
  }
};

// From the scene; degree < 0 keeps the scene's. Throws std::invalid_argument on a scene that
// cannot be modelled (degree out of range, empty wavelength band, zoom on a lens without zoom).
ExpansionSetup make_setup(const LensSystem& lens, const Scene& scene, int degree = -1);

// The setup's variables as the construction kit's ExpansionSpace (optics/expansion.h): degree,
// scales and offsets of setup.inputs, λ and zoom as constants when they are fixed. Every
// expansion below starts from optics::ray_variables / lambda_variable / zoom_variable of it and
// pushes the series through optics::transfer (walk.h): one way to expand a path.
optics::ExpansionSpace expansion_space(const ExpansionSetup& setup);

// The setup as text, one item per line (the degree, each input with offset and scale, the
// entrance plane, the outputs built, the path options), for `--print-after=setup`; deterministic
// (numbers in their shortest round-trip form).
std::string to_text(const ExpansionSetup& setup);

// Output names in order (spelled by polyc.h: POLYC_OUTPUT_*, names::stop_output,
// names::jacobian_output): x, y[, dx, dy][, stop1_x, stop1_y, ...][, T][, jac_x_<in>..., jac_y_<in>...].
// Positions in mm at the sensor plane / stop plane; T is the transmittance (0..1); jac_o_i is
// ∂o/∂i per physical unit of input i. With setup.reflections a path with `reflections` reflections
// (a ghost: 2) has T_refract, cos_r1, cos_r2 in the place of T.
// `validity`: the path's validity output names (walk.h validity_names), placed after T.
std::vector<std::string> output_names(const ExpansionSetup& setup, int stop_passes, int reflections = 0,
                                      const std::vector<std::string>& validity = {});

// The expansion of one path by walking all its events with series arithmetic (the same walk as
// optics::expand_path, plus the stop passes and T).
poly::PolySystem expand_path(const LightPath& path, const ExpansionSetup& setup);

struct ExpandTimings {
  double prefix_s = 0, suffix_s = 0, ghosts_s = 0, total_s = 0; // wall-clock per stage
  int threads = 1;
  int suffix_maps = 0, compositions = 0;
};

// Every path of enumerate_paths(lens, setup.scene, setup.path_options), in that order, with the
// shared prefix/suffix scheme. threads <= 0: one per hardware thread (at most 2 here). With
// `only_ghosts` (pairs of 0-based surfaces, second reflection I < first J): of the ghosts just
// those, still in that order, the shared walks cut short where no listed ghost needs them.
std::vector<poly::PolySystem> expand_all(const LensSystem& lens, const ExpansionSetup& setup,
                                         ExpandTimings* timings = nullptr, int threads = 0,
                                         const std::vector<std::pair<int, int>>* only_ghosts = nullptr);

// The exact values of the same outputs for one ray given by its physical inputs (one per
// setup.inputs entry): the exact tracer through the same events, the Fresnel product in double,
// the Jacobian by central differences. status says whether the ray got through.
struct ExactOutputs {
  WalkStatus status;
  std::vector<double> values;
};
ExactOutputs exact_outputs(const LightPath& path, const ExpansionSetup& setup, const double* physical);

} // namespace polyc::paths
