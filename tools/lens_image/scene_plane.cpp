// The scene plane's geometry and its content's radiance.
#include "tools/lens_image/scene_plane.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace polyc::lens_image {
namespace {

std::string mm(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g mm", v);
  return buf;
}

} // namespace

std::optional<PlaneHit> intersect(const PlaneGeometry& p, double x, double y, double dx, double dy) {
  const double d2 = dx * dx + dy * dy;
  if (!(d2 < 1.0)) return std::nullopt;
  const double dz = -std::sqrt(1.0 - d2);
  const double a = p.tilt_deg * std::numbers::pi / 180.0;
  // Plane through (0, 0, −D) with normal n = (0, sin a, cos a); its axes e_x = (1, 0, 0) and
  // e_y = (0, cos a, −sin a): the +y half (the picture's top) lies farther for a > 0.
  const double ny = std::sin(a), nz = std::cos(a);
  const double along = ny * dy + nz * dz; // n · direction
  if (!(std::abs(along) > 1e-12)) return std::nullopt;
  const double t = (ny * (0.0 - y) + nz * (-p.distance_mm - 0.0)) / along;
  if (!(t > 0) || !std::isfinite(t)) return std::nullopt;
  const double px = x + t * dx, py = y + t * dy, pz = t * dz + p.distance_mm; // relative to the plane's centre
  const double u = px, v = py * std::cos(a) - pz * std::sin(a);
  return PlaneHit{0.5 - u / p.width_mm, 0.5 - v / p.height_mm};
}

double lens_front_reach(const LensSystem& lens, int zoom) {
  double reach = 0.0;
  for (std::size_t i = 0; i < lens.surfaces.size(); ++i) {
    const Surface& s = lens.surfaces[i];
    const double z0 = lens.vertex_z(static_cast<int>(i), zoom);
    const int steps = 64;
    for (int k = 0; k <= steps; ++k) {
      const double sag = s.sag(s.semi_aperture * k / steps);
      if (std::isfinite(sag)) reach = std::max(reach, -(z0 + sag));
    }
  }
  return reach;
}

void check_plane(const PlaneGeometry& p, const LensSystem& lens, int zoom) {
  if (!(p.distance_mm > 0) || !std::isfinite(p.distance_mm))
    throw std::invalid_argument("the scene distance must be a positive length in front of the first vertex, got " +
                                mm(p.distance_mm));
  if (!(std::abs(p.tilt_deg) < 80))
    throw std::invalid_argument("the scene tilt must lie within ±80°, got " + std::to_string(p.tilt_deg) + "°");
  if (!(p.width_mm > 0) || !std::isfinite(p.width_mm) || !(p.height_mm > 0) || !std::isfinite(p.height_mm))
    throw std::invalid_argument("the scene's size must be positive, got " + mm(p.width_mm) + " × " + mm(p.height_mm));
  const double reach = lens_front_reach(lens, zoom);
  double aperture = 0;
  for (const Surface& s : lens.surfaces) aperture = std::max(aperture, s.semi_aperture);
  // The plane's nearest point over the lens's cross-section: the tilt brings one side closer.
  const double nearest = p.distance_mm - aperture * std::abs(std::tan(p.tilt_deg * std::numbers::pi / 180.0));
  if (!(nearest > reach))
    throw std::invalid_argument("the scene plane at " + mm(p.distance_mm) +
                                (p.tilt_deg != 0 ? " (tilted " + std::to_string(p.tilt_deg) + "°)" : std::string()) +
                                " lies inside the lens: its surfaces reach " + mm(reach) +
                                " in front of the first vertex within a semi-aperture of " + mm(aperture) +
                                "; put the scene farther away");
}

SceneContent::SceneContent(Picture picture, const RgbUpsampling& upsampling) : mix_(picture.width(), picture.height()) {
  for (int j = 0; j < picture.height(); ++j)
    for (int i = 0; i < picture.width(); ++i) {
      const double* p = picture.image().pixel(i, j);
      const auto m = upsampling.mix({p[0], p[1], p[2]});
      std::copy(m.begin(), m.end(), mix_.pixel(i, j));
    }
}

std::optional<double> SceneContent::aspect() const {
  if (target_) return std::nullopt;
  return double(mix_.height()) / mix_.width();
}

double SceneContent::radiance(const PlaneHit& hit, double nm, double aspect) const {
  if (target_) return target_->radiance(hit.s, hit.t, aspect);
  // Bilinear in the band mix (linear in RGB, so the same as mixing the interpolated RGB).
  const int w = mix_.width(), h = mix_.height();
  const double px = std::clamp(hit.s * w - 0.5, 0.0, w - 1.0), py = std::clamp(hit.t * h - 0.5, 0.0, h - 1.0);
  const int i0 = std::min(static_cast<int>(px), w - 1), j0 = std::min(static_cast<int>(py), h - 1);
  const int i1 = std::min(i0 + 1, w - 1), j1 = std::min(j0 + 1, h - 1);
  const double fx = px - i0, fy = py - j0;
  const auto b = RgbUpsampling::bands(nm);
  auto at = [&](int i, int j) {
    const double* m = mix_.pixel(i, j);
    return m[0] * b[0] + m[1] * b[1] + m[2] * b[2];
  };
  return (at(i0, j0) * (1 - fx) + at(i1, j0) * fx) * (1 - fy) + (at(i0, j1) * (1 - fx) + at(i1, j1) * fx) * fy;
}

bool SceneContent::unbounded() const {
  return target_ && (target_->kind == Target::Kind::White || target_->kind == Target::Kind::Checkerboard);
}

std::string SceneContent::describe() const {
  if (target_) return target_->describe();
  return "picture " + std::to_string(mix_.width()) + "x" + std::to_string(mix_.height());
}

} // namespace polyc::lens_image
