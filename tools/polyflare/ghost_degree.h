// Per-ghost degree for a flare render. Most ghosts are right at a low degree, but a few have
// Taylor series that converge slowly over the pupil (on the tessar, the double reflection between
// its outer surfaces puts 30 % too much light on the film at degree 3). Each ghost gets the lowest
// degree whose render of the scene's light delivers the flux exact tracing delivers to the film.
#pragma once
#include "compiler/passes/degree_select.h"
#include "compiler/paths/expand.h"
#include "runtime/flare/light.h"
#include "runtime/flare/path_evaluator.h"

#include <cstdint>
#include <string>
#include <vector>

namespace polyc::flare::tool {

struct FluxDegreeOptions {
  int min_degree = 3, max_degree = 9;
  double flux_tolerance = 0.02;                       // relative to the ghost's own film flux
  int grid = 64;                                      // entrance rays per side of the entrance disc
  int wavelengths = 3;                                // spread over the band when λ is a variable
  Light light;                                        // direction (and distance) of the scene's light
  double iris_radius = 0;                             // mm; the circle through the iris's corners
  double film_half_width = 18, film_half_height = 12; // mm
  int threads = 2;
};

// A grid of entrance rays over `disc` (o.grid a side, inside the disc) at o.wavelengths
// wavelengths over the band (or the scene's one wavelength), with their irradiance factors.
struct GridRays {
  std::vector<float> x, y, dx, dy, lambda;
  std::vector<double> irradiance;
  RayBatch batch() const { return {x.size(), x.data(), y.data(), dx.data(), dy.data(), lambda.data()}; }
};
GridRays grid_rays(const EntranceDisc& disc, const paths::ExpansionSetup& setup, const FluxDegreeOptions& o);

// The grid rays through one path: per ray `valid` (the evaluator's) and `through` (inside the
// iris circle at every stop pass and on the valid side of every validity margin), and the flux
// Σ T · irradiance (Σ irradiance without `transmittance`) of those that land on the film.
struct GridLanding {
  double flux = 0;
  int landed = 0;
  std::vector<std::uint8_t> through, valid;
  std::vector<double> weight;    // per ray: what it adds to flux (0 where it does not land)
  std::vector<std::uint8_t> cut; // per ray: inside the iris circle but on the lost side of a margin
};
GridLanding land_grid(const PathEvaluator& e, std::size_t index, const GridRays& g, const FluxDegreeOptions& o,
                      bool transmittance = true);

// The pipeline's "degree" stage for a flare: passes::DegreeChoice per path, with error[i] the
// relative film-flux error (polynomial − exact) / exact flux (at least 1e-3 of the brightest
// ghost's) of degree min_degree + i. `systems` (one per path, in the same order) are expanded at
// max_degree; each is replaced by its truncation to the chosen degree. The image path, and ghosts whose flux (exact and at min_degree)
// is below 1e-3 of the brightest ghost's (invisible next to it), keep min_degree.
std::vector<passes::DegreeChoice> choose_ghost_degrees(const std::vector<paths::LightPath>& paths,
                                                       const paths::ExpansionSetup& setup,
                                                       std::vector<poly::PolySystem>& systems,
                                                       const FluxDegreeOptions& options);

// One line per ghost that needed more than min_degree (and a summary line).
std::string format_degree_choices(const std::vector<passes::DegreeChoice>& choices, int min_degree);

} // namespace polyc::flare::tool
