// Refraction and reflection at a surface, templated on the scalar type: the ray at the vertex
// plane maps to the ray at the same plane, the true intersection projected back along the new
// direction (paper Fig. 2). Snell's law in vector form, so every shape shares one code path.
#pragma once
#include "compiler/optics/surface_intersection.h"

#include <cmath>

namespace polyc::optics {

// Backwards: the new direction runs against the one the path expects after this event (the
// incoming sign of dz for a refraction, the opposite sign for a reflection), or parallel to the
// vertex plane.
enum class InterfaceStatus { Ok, Missed, TotalInternalReflection, Backwards };

// What happened at the surface, for callers that need more than the outgoing ray: the hit point
// (semi-aperture tests) and the cosines of the angles of incidence and exit (Fresnel factors).
template <class S> struct InterfaceHit {
  SurfaceHit<S> surface;
  S cos_incidence = 1.0; // |n·d| before, ≥ 0
  S cos_exit = 1.0;      // |n·d'| after (equals cos_incidence for a reflection)
};

// New direction after refraction from index n1 into n2 (eta = n1 / n2) or reflection, at the unit
// normal (nx, ny, nz); d is the unit direction (dx, dy, dz), updated in place. Returns false on
// total internal reflection. With s = sgn(n·d): d' = η d + (s sqrt(1 − η² (1 − (n·d)²)) − η n·d) n.
template <class S>
bool redirect(bool reflect, const S& eta, const S& nx, const S& ny, const S& nz, S& dx, S& dy, S& dz,
              S* cos_incidence = nullptr, S* cos_exit = nullptr) {
  using std::sqrt;
  const S cosi = nx * dx + ny * dy + nz * dz;
  const double s = sign_of(cosi);
  if (reflect) {
    const S twice = 2.0 * cosi;
    dx -= twice * nx;
    dy -= twice * ny;
    dz -= twice * nz;
    if (cos_incidence) *cos_incidence = s * cosi;
    if (cos_exit) *cos_exit = s * cosi;
    return true;
  }
  const S k = 1.0 - eta * eta * (1.0 - cosi * cosi);
  if (!(value(k) >= 0.0)) return false;
  const S cost = sqrt(k);
  const S along_normal = s * cost - eta * cosi;
  dx = eta * dx + along_normal * nx;
  dy = eta * dy + along_normal * ny;
  dz = eta * dz + along_normal * nz;
  if (cos_incidence) *cos_incidence = s * cosi;
  if (cos_exit) *cos_exit = cost;
  return true;
}

// The interface event: intersect, redirect, project back to the vertex plane. n1 is the index the
// light comes from, n2 the one it enters (ignored for a reflection). On failure the ray is left
// unchanged and the status says why.
template <class S>
InterfaceStatus apply_interface(const SurfaceGeometry& g, bool reflect, const S& n1, const S& n2, Ray<S>& ray,
                                InterfaceHit<S>* info = nullptr) {
  const S dz = direction_z(ray);
  InterfaceHit<S> local;
  InterfaceHit<S>& h = info ? *info : local;
  if (intersect_surface(g, ray, dz, h.surface) != HitStatus::Ok) return InterfaceStatus::Missed;
  S dx = ray.dx, dy = ray.dy, dz2 = dz;
  const S eta = reflect ? S(1.0) : S(n1 / n2);
  if (!redirect(reflect, eta, h.surface.nx, h.surface.ny, h.surface.nz, dx, dy, dz2, &h.cos_incidence, &h.cos_exit))
    return InterfaceStatus::TotalInternalReflection;
  // The path knows the direction: a refraction keeps the sign of dz, a reflection flips it. A
  // steep normal can turn a refracted ray back (or fail to turn a reflected one): stop here.
  const int expected = reflect ? -ray.direction : ray.direction;
  if (!(double(expected) * value(dz2) > 0.0)) return InterfaceStatus::Backwards;
  if (g.flat()) {
    ray.x = h.surface.x; // the hit lies in the vertex plane
    ray.y = h.surface.y;
    ray.t_origin = 0.0;
  } else {
    const S back = h.surface.z / dz2;
    ray.x = h.surface.x - back * dx;
    ray.y = h.surface.y - back * dy;
    ray.t_origin = value(back); // the light is at the hit, `back` along the ray from the plane point
  }
  ray.dx = dx;
  ray.dy = dy;
  ray.direction = expected;
  return InterfaceStatus::Ok;
}

// Free flight over the signed axial distance z_to − z_from (negative when the light travels
// towards −z): x += dx · distance / dz.
// The light itself does not move: its position along the line is now `step` further back.
template <class S> void propagate(Ray<S>& ray, const S& distance) {
  const S step = distance / direction_z(ray);
  ray.x += ray.dx * step;
  ray.y += ray.dy * step;
  ray.t_origin -= value(step);
}

} // namespace polyc::optics
