// Entrance rays of a point light: a parallel beam, or a diverging one from a near source.
#include "runtime/flare/light.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace polyc::flare {

void Light::validate() const {
  if (!std::isfinite(dx) || !std::isfinite(dy) || dx * dx + dy * dy >= 0.999)
    throw std::invalid_argument("light direction (dx, dy) must lie inside the unit disc "
                                "(dx² + dy² < 0.999)");
  if (!(distance_mm >= 0.0) || !std::isfinite(distance_mm))
    throw std::invalid_argument("light distance must be >= 0 mm (0 = infinity)");
  if (!(illuminance_lux > 0.0) || !std::isfinite(illuminance_lux))
    throw std::invalid_argument("light illuminance must be > 0 lux");
}

std::string Light::describe() const {
  char buf[160];
  if (distance_mm > 0)
    std::snprintf(buf, sizeof buf, "point at %g mm, direction (%g, %g), %g lux, ", distance_mm, dx, dy,
                  illuminance_lux);
  else std::snprintf(buf, sizeof buf, "point at infinity, direction (%g, %g), %g lux, ", dx, dy, illuminance_lux);
  return buf + spectrum.describe();
}

Light::EntranceRay Light::ray_at(double x, double y) const {
  const double dz = std::sqrt(1.0 - dx * dx - dy * dy);
  if (distance_mm <= 0) return {dx, dy, dz};
  // Source position S = -distance * d; the ray to (x, y, 0) has direction (p - S) / |p - S|.
  const double vx = x + distance_mm * dx, vy = y + distance_mm * dy, vz = distance_mm * dz;
  const double r2 = vx * vx + vy * vy + vz * vz, r = std::sqrt(r2);
  const double falloff = distance_mm * distance_mm / r2;
  return {vx / r, vy / r, falloff * vz / r};
}

} // namespace polyc::flare
