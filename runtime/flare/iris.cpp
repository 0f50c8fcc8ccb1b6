// Iris geometry: the circumscribed-circle early-out and the polygon's edge normals.
#include "runtime/flare/iris.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

namespace polyc::flare {

Iris::Iris(double radius_mm, int blades, double rotation_deg)
    : radius_(radius_mm), radius2_(radius_mm * radius_mm), apothem_(radius_mm), blades_(blades),
      rotation_deg_(rotation_deg) {
  if (!(radius_mm > 0.0) || !std::isfinite(radius_mm))
    throw std::invalid_argument("iris radius must be a positive number of mm");
  if (blades != 0 && (blades < 3 || blades > 64))
    throw std::invalid_argument("iris blades must be 0 (circle) or 3..64, got " + std::to_string(blades));
  if (blades == 0) return;
  const double pi = std::numbers::pi;
  apothem_ = radius_mm * std::cos(pi / blades);
  const double first = rotation_deg * pi / 180.0;
  for (int k = 0; k < blades; ++k) {
    // The edge between vertices k and k+1 faces the bisecting angle.
    const double a = first + (2.0 * k + 1.0) * pi / blades;
    edges_.push_back({std::cos(a), std::sin(a)});
  }
}

double Iris::area() const {
  if (blades_ == 0) return std::numbers::pi * radius2_;
  return 0.5 * blades_ * radius2_ * std::sin(2.0 * std::numbers::pi / blades_);
}

std::vector<Iris::HalfPlane> Iris::half_planes(int circle_sides) const {
  std::vector<HalfPlane> out;
  if (blades_ > 0) {
    for (const Edge& e : edges_) out.push_back({e.nx, e.ny, apothem_});
    return out;
  }
  const int n = std::max(circle_sides, 8);
  const double pi = std::numbers::pi;
  // Circumradius R with n/2 R² sin(2π/n) = π r²; the apothem is R cos(π/n).
  const double big = radius_ * std::sqrt(pi / (0.5 * n * std::sin(2 * pi / n)));
  for (int k = 0; k < n; ++k) {
    const double a = (2.0 * k + 1.0) * pi / n;
    out.push_back({std::cos(a), std::sin(a), big * std::cos(pi / n)});
  }
  return out;
}

std::string Iris::describe() const {
  char buf[96];
  if (blades_ == 0) std::snprintf(buf, sizeof buf, "circle r=%g mm", radius_);
  else std::snprintf(buf, sizeof buf, "%d blades r=%g mm rot=%g deg", blades_, radius_, rotation_deg_);
  return buf;
}

} // namespace polyc::flare
