// What a walk of the camera path (from the sensor) or the light-trace path (from the scene)
// collects beside the ray: the stop pass, the Fresnel product, and (x² + y²)/r² at the hit of every
// other clear semi-aperture, the outputs that say a ray is vignetted.
#pragma once
#include "compiler/optics/transfer.h"
#include "compiler/paths/walk.h"

#include <cstddef>
#include <vector>

namespace polyc::camera {

// Geometry: CameraGeometry or LightTraceGeometry (a path, its stop event and surface).
template <class Geometry, class S> struct StopWalk {
  const Geometry& g;
  const S& lambda_nm;
  S stop_x = 0.0, stop_y = 0.0, transmittance = 1.0;
  std::vector<S> apertures;
  void operator()(const optics::Event& e, std::size_t i, const optics::Ray<S>& ray,
                  const optics::InterfaceHit<S>* hit) {
    if (i == g.stop_event) stop_x = ray.x, stop_y = ray.y;
    if (!hit) return;
    transmittance = transmittance * paths::fresnel_factor(e, g.path.beyond[i], *hit, lambda_nm);
    if (e.semi_aperture > 0.0 && e.surface != g.stop_surface) {
      const double r2 = e.semi_aperture * e.semi_aperture;
      apertures.push_back((hit->surface.x * hit->surface.x + hit->surface.y * hit->surface.y) / r2);
    }
  }
};

} // namespace polyc::camera
