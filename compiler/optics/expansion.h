// The construction kit (paper eqs. 9–10): a path's Taylor expansion built two ways that agree to
// rounding — one Tps ray pushed through every event, or per-element polynomial systems composed
// with truncation — over the reduced ray at the path's first plane, optionally λ and zoom.
#pragma once
#include "compiler/optics/field_map.h"
#include "compiler/optics/path.h"
#include "compiler/optics/ray.h"
#include "compiler/poly/tps_system.h"
#include "frontend/dispersion.h"
#include "polyc/polyc.h"

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace polyc::optics {

// Thrown when a path cannot be expanded: its expansion point misses a surface or meets total
// internal reflection, or the space is malformed.
struct ExpansionError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Variables u of the expansion, in this order: x, y, dx, dy, then λ and zoom when they vary.
// Physical value = centre + scale · u, so a scale of the physical range gives O(1) variables.
struct ExpansionSpace {
  int degree = 3;
  Ray<double> centre;                      // expansion point at the first plane (default: the axis)
  std::array<double, 4> scale{1, 1, 1, 1}; // per ray component
  double lambda_nm = kLambdaD_nm;          // wavelength, or its centre when it varies
  double lambda_scale = 0.0;               // > 0: λ = lambda_nm + lambda_scale · u_λ is a variable
  double zoom = 0.0;                       // zoom parameter t ∈ [0, 1], or its centre
  double zoom_scale = 0.0;                 // > 0: t = zoom + zoom_scale · u_t is a variable
  // The direction variables: the cosines (dx, dy), or field coordinates (a, b) = scale · u whose
  // direction is composed into the series (field_map.h); those need the expansion on the axis.
  FieldMap field_map = FieldMap::Cosines;

  int variables() const { return 4 + (lambda_scale > 0) + (zoom_scale > 0); }
  int lambda_variable() const { return lambda_scale > 0 ? 4 : -1; }
  int zoom_variable() const { return zoom_scale > 0 ? 4 + (lambda_scale > 0) : -1; }
  // Names (polyc.h's POLYC_INPUT_*), offsets and scales, as the PolySystem inputs: the one
  // definition of the variable layout, which the paths stage uses as well.
  std::vector<poly::Variable> inputs() const;
};

// The ray variables of `space` as series (x = centre.x + scale · u_x, ...), and λ and zoom as
// series or constants: the starting point for pushing a Tps ray through any event sequence.
Ray<poly::Tps> ray_variables(const ExpansionSpace& space);
poly::Tps lambda_variable(const ExpansionSpace& space);
poly::Tps zoom_variable(const ExpansionSpace& space);

struct RecordedSeries {
  std::string label;
  int surface = -1;
  poly::TpsSystem ray; // x, y, dx, dy at the Record event
  int direction = +1;
};

struct PathExpansion {
  poly::TpsSystem ray; // x, y, dx, dy at the end of the path, over space.variables()
  int direction = +1;  // sign of dz at the end
  std::vector<RecordedSeries> records;
};

// Push one Tps ray through the whole path. Throws ExpansionError when the expansion point fails.
PathExpansion expand_path(const Path& path, const ExpansionSpace& space);

// One event as a polynomial system: inputs (δx, δy, δdx, δdy, then u_λ, u_zoom as in `space`),
// the deviation from the ray `at` (given at the event's input plane, with its direction sign);
// outputs x', y', dx', dy' (absolute) and the extra variables passed through. `direction_out`
// receives the sign of dz after the event.
poly::TpsSystem element_system(const Event& event, const ExpansionSpace& space, const Ray<double>& at,
                               int* direction_out = nullptr);

// The same path expansion as expand_path(...).ray, by composing element_system()s one after the
// other with truncation: trunc(g ∘ f, n) = trunc(g ∘ trunc(f, n), n).
poly::TpsSystem compose_path(const Path& path, const ExpansionSpace& space);

// Output names of a ray system.
inline const std::array<const char*, 4> kRayOutputNames{POLYC_OUTPUT_X, POLYC_OUTPUT_Y, POLYC_OUTPUT_DX,
                                                        POLYC_OUTPUT_DY};

} // namespace polyc::optics
