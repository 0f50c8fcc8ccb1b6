// Field-angle input coordinates for wide fields: the incoming direction (dx, dy) = sin θ (cos φ,
// sin φ) relabelled as g(θ) (cos φ, sin φ) with a fisheye's radial map g, so that a fisheye's
// image height r ≈ f g(θ) is near linear in the input. Written once on the scalar type: with
// double it converts rays for the exact tracer, with Tps it composes the change of coordinates
// into the expansion (each map's direction is a · h(a² + b²), h analytic at the axis).
#pragma once
#include "polyc/polyc.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace polyc::optics {

enum class FieldMap {
  Cosines,       // (dx, dy) themselves: sin θ (cos φ, sin φ)
  Equidistant,   // θ (cos φ, sin φ), θ in radians
  Stereographic, // 2 tan(θ/2) (cos φ, sin φ)
  Equisolid,     // 2 sin(θ/2) (cos φ, sin φ)
};

inline const char* field_map_name(FieldMap m) {
  switch (m) {
  case FieldMap::Cosines: return "cosines";
  case FieldMap::Equidistant: return "equidistant";
  case FieldMap::Stereographic: return "stereographic";
  case FieldMap::Equisolid: return "equisolid";
  }
  return "cosines";
}

// Throws std::invalid_argument naming the valid values.
inline FieldMap parse_field_map(const std::string& name) {
  for (FieldMap m : {FieldMap::Cosines, FieldMap::Equidistant, FieldMap::Stereographic, FieldMap::Equisolid})
    if (name == field_map_name(m)) return m;
  throw std::invalid_argument("unknown field map '" + name +
                              "' (expected cosines, equidistant, stereographic or equisolid)");
}

// The input names of the two direction coordinates (polyc.h): dx, dy for the cosines.
inline const char* field_input_name(FieldMap m, char axis) {
  const bool x = axis == 'x';
  switch (m) {
  case FieldMap::Cosines: return x ? POLYC_INPUT_DX : POLYC_INPUT_DY;
  case FieldMap::Equidistant: return x ? POLYC_INPUT_THETA_X : POLYC_INPUT_THETA_Y;
  case FieldMap::Stereographic: return x ? POLYC_INPUT_STEREO_X : POLYC_INPUT_STEREO_Y;
  case FieldMap::Equisolid: return x ? POLYC_INPUT_EQUISOLID_X : POLYC_INPUT_EQUISOLID_Y;
  }
  return POLYC_INPUT_DX;
}

// g(θ) / sin θ as a function of c = cos θ (≥ 0, a forward ray): the factor that takes the
// direction cosines to the field coordinates, (a, b) = k (dx, dy).
inline double field_factor(FieldMap m, double sin_theta, double cos_theta) {
  switch (m) {
  case FieldMap::Cosines: return 1.0;
  case FieldMap::Equidistant:
    return sin_theta < 1e-8 ? 1.0 + sin_theta * sin_theta / 6 : std::atan2(sin_theta, cos_theta) / sin_theta;
  case FieldMap::Stereographic: return 2.0 / (1.0 + cos_theta);
  case FieldMap::Equisolid: return std::sqrt(2.0 / (1.0 + cos_theta));
  }
  return 1.0;
}

// The field radius ρ = g(θ) of a ray at θ = 90°: coordinates beyond it are not forward rays.
inline double field_radius_at_90(FieldMap m) {
  switch (m) {
  case FieldMap::Cosines: return 1.0;
  case FieldMap::Equidistant: return M_PI / 2;
  case FieldMap::Stereographic: return 2.0;
  case FieldMap::Equisolid: return std::sqrt(2.0);
  }
  return 1.0;
}

// Direction cosines → field coordinates (the caller's conversion; polyc_field_coordinates in
// polyc.h is the same for hosts). Needs dx² + dy² ≤ 1.
inline void field_of_direction(FieldMap m, double dx, double dy, double& a, double& b) {
  const double s2 = dx * dx + dy * dy;
  const double k = field_factor(m, std::sqrt(s2), std::sqrt(std::max(0.0, 1.0 - s2)));
  a = k * dx;
  b = k * dy;
}

namespace detail {
// sin(√s) / √s: closed form in double, its Taylor series in s (to the series' degree) otherwise.
inline double sinc_sqrt(double s) {
  if (s < 1e-6) return 1.0 - s / 6 + s * s / 120;
  const double r = std::sqrt(s);
  return std::sin(r) / r;
}
template <class S> S sinc_sqrt(const S& s) {
  // Σ (−s)^k / (2k + 1)!, Horner from the highest power the truncation keeps.
  const int terms = s.degree() / 2 + 1;
  S sum = s * 0.0 + 1.0;
  for (int k = terms; k >= 1; --k) sum = 1.0 - s * sum * (1.0 / ((2.0 * k) * (2.0 * k + 1.0)));
  return sum;
}
inline double sqrt_of(double v) { return std::sqrt(v); }
template <class S> S sqrt_of(const S& v) { return sqrt(v); }
} // namespace detail

// Field coordinates → direction cosines, for S = double and S = Tps alike: (dx, dy) = h(ρ²) (a,
// b) with h = sin ρ / ρ, 1 / (1 + ρ²/4), √(1 − ρ²/4). The double version of a coordinate beyond
// 90° (ρ > field_radius_at_90) is not a forward ray: see direction_of_field_checked.
template <class S> void direction_of_field(FieldMap m, const S& a, const S& b, S& dx, S& dy) {
  if (m == FieldMap::Cosines) {
    dx = a;
    dy = b;
    return;
  }
  const S s = a * a + b * b;
  S h = s;
  switch (m) {
  case FieldMap::Equidistant: h = detail::sinc_sqrt(s); break;
  case FieldMap::Stereographic: h = 1.0 / (s * 0.25 + 1.0); break;
  case FieldMap::Equisolid: h = detail::sqrt_of(1.0 - s * 0.25); break;
  case FieldMap::Cosines: break;
  }
  dx = a * h;
  dy = b * h;
}

// false (and NaN directions) beyond 90°, where the map does not describe a forward ray.
inline bool direction_of_field_checked(FieldMap m, double a, double b, double& dx, double& dy) {
  const double r = std::hypot(a, b), limit = field_radius_at_90(m);
  if (m != FieldMap::Cosines && !(r <= limit)) {
    dx = dy = NAN;
    return false;
  }
  direction_of_field(m, a, b, dx, dy);
  return true;
}

} // namespace polyc::optics
