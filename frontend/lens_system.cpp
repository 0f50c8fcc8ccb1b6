// Small derived quantities of the lens model (z positions, sags, lookups).
#include "frontend/lens_system.h"

#include "frontend/print.h"

#include <cmath>
#include <limits>

namespace polyc {

std::string Medium::display_name() const {
  if (!name.empty()) return name;
  if (dispersion.model == Dispersion::Model::Abbe)
    return frontend::format_number(dispersion.nd) + "/" + frontend::format_number(dispersion.vd);
  return "n=" + frontend::format_number(nd());
}

double Surface::thickness_at(int zoom) const {
  if (thickness.empty()) return 0;
  if (thickness.size() == 1 || zoom < 0) return thickness.front();
  if (zoom >= int(thickness.size())) return thickness.back();
  return thickness[size_t(zoom)];
}

double Surface::sag(double h) const {
  if (shape == SurfaceShape::Flat) return 0;
  const double c = curvature();
  const double k = shape == SurfaceShape::Asphere ? asphere.conic : 0.0;
  const double h2 = h * h;
  const double disc = 1 - (1 + k) * c * c * h2;
  if (disc < 0) return std::numeric_limits<double>::quiet_NaN();
  double z = c * h2 / (1 + std::sqrt(disc));
  if (shape == SurfaceShape::Asphere) {
    double hp = h2 * h2;
    for (double a : asphere.a) {
      z += a * hp;
      hp *= h2;
    }
  }
  return z;
}

bool Surface::operator==(const Surface& o) const {
  return shape == o.shape && radius == o.radius && asphere == o.asphere && thickness == o.thickness &&
         medium == o.medium && semi_aperture == o.semi_aperture && coating == o.coating && is_stop == o.is_stop &&
         iris == o.iris;
}

int LensSystem::zoom_index(const std::string& n) const {
  for (size_t i = 0; i < zoom_positions.size(); ++i)
    if (zoom_positions[i] == n) return int(i);
  return -1;
}

double LensSystem::vertex_z(int surface, int zoom) const {
  double z = 0;
  for (int i = 0; i < surface && i < int(surfaces.size()); ++i) z += surfaces[size_t(i)].thickness_at(zoom);
  return z;
}

double LensSystem::sensor_z(int zoom) const { return vertex_z(int(surfaces.size()), zoom); }

const Medium& LensSystem::medium_before(int surface) const {
  if (surface <= 0 || surfaces.empty()) return object_medium;
  return surfaces[size_t(std::min<int>(surface, int(surfaces.size()))) - 1].medium;
}

bool LensSystem::same_medium_across(int surface) const {
  if (surface < 0 || surface >= int(surfaces.size())) return false;
  return surfaces[size_t(surface)].medium.dispersion == medium_before(surface).dispersion;
}

} // namespace polyc
