// The reduced ray (x, y, dx, dy) at a plane z = const (paper eq. 3), templated on the scalar type,
// plus the sign of dz that the path knows (light travels towards −z between two reflections).
#pragma once
#include "compiler/optics/scalar.h"

#include <cmath>
#include <limits>

namespace polyc::optics {

template <class S> struct Ray {
  S x = 0.0, y = 0.0;   // position in the plane, mm
  S dx = 0.0, dy = 0.0; // x and y components of the unit direction
  int direction = +1;   // sign of dz: +1 towards +z (the sensor), −1 after an odd number of reflections
  // Where the light physically is on this line: the signed path length from the point (x, y) in
  // the plane to it, at the expansion point (a branch decision, so a double). After an interface
  // it is the hit point; −∞ (an input ray) means anywhere before the plane. The next surface
  // must be met at t ≥ t_origin (docs/optics.md, "first forward intersection").
  double t_origin = -std::numeric_limits<double>::infinity();
};

// dz = ±sqrt(1 − dx² − dy²) (paper eq. 2 with the path's sign).
template <class S> S direction_z(const Ray<S>& r) {
  using std::sqrt;
  return double(r.direction) * sqrt(1.0 - r.dx * r.dx - r.dy * r.dy);
}

// A direction is valid when dx² + dy² < 1 strictly (dz = 0 runs parallel to every plane).
template <class S> bool valid_direction(const Ray<S>& r) {
  const double dx = value(r.dx), dy = value(r.dy);
  return std::isfinite(dx) && std::isfinite(dy) && std::isfinite(value(r.x)) && std::isfinite(value(r.y)) &&
         dx * dx + dy * dy < 1.0;
}

} // namespace polyc::optics
