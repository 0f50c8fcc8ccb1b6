// One light path, event by event, for any scalar type: with double this is the exact sequential
// ray tracer, with poly::Tps it produces the Taylor expansion of the whole path. The one place
// where Path events are given their meaning.
#pragma once
#include "compiler/optics/interface.h"
#include "compiler/optics/path.h"
#include "compiler/optics/status.h"
#include "frontend/dispersion.h"

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

namespace polyc::optics {

// n(λ) of a medium in the scalar type of λ; nullptr means vacuum/air (n = 1).
template <class S> S index_of(const Dispersion* medium, const S& lambda_nm) {
  if (!medium) return S(1.0);
  return refractive_index<S>(*medium, lambda_nm);
}

// The signed distance of a Propagate event at zoom parameter t ∈ [0, 1].
template <class S> S distance_of(const Event& e, const S& zoom) {
  S d = e.distance;
  if (e.distance_t1 != 0.0 || e.distance_t2 != 0.0) d = d + (e.distance_t1 + e.distance_t2 * zoom) * zoom;
  return d;
}

// Apply one event. For interfaces `hit` (if given) receives the intersection and the angles.
template <class S>
RayStatus apply_event(const Event& e, Ray<S>& ray, const S& lambda_nm, const S& zoom, InterfaceHit<S>* hit = nullptr) {
  switch (e.kind) {
  case EventKind::Propagate: propagate(ray, distance_of(e, zoom)); return RayStatus::Ok;
  case EventKind::Record: return RayStatus::Ok;
  case EventKind::Refract:
  case EventKind::Reflect: {
    const bool reflect = e.kind == EventKind::Reflect;
    const S n1 = index_of(e.before, lambda_nm);
    const S n2 = reflect ? n1 : index_of(e.after, lambda_nm);
    switch (apply_interface(geometry_of(e), reflect, n1, n2, ray, hit)) {
    case InterfaceStatus::Ok: return RayStatus::Ok;
    case InterfaceStatus::Missed: return RayStatus::Missed;
    case InterfaceStatus::TotalInternalReflection: return RayStatus::TotalInternalReflection;
    case InterfaceStatus::Backwards: return RayStatus::Backwards;
    }
  }
  }
  return RayStatus::Ok;
}

// The vignetting rule of the exact tracer, for observers with S = double: after event i of the
// path the ray lies outside the event's clear semi-aperture (0 = unlimited), tested where the ray
// meets the surface — at the true hit point of an interface, at the recorded ray of a Record (a
// stop pass: at the vertex plane of a pure aperture, which is its hit; at the hit of the stop's own
// interface event for a stop that is a surface, Event::at_hit).
inline bool outside_semi_aperture(const Path& path, std::size_t i, const Ray<double>& ray_after,
                                  const InterfaceHit<double>* hit) {
  const Event& e = path.events[i];
  const double r = e.semi_aperture;
  auto outside = [r](double x, double y) { return r > 0.0 && x * x + y * y > r * r; };
  if (e.kind == EventKind::Record) return outside(ray_after.x, ray_after.y);
  return hit && outside(hit->surface.x, hit->surface.y);
}

// Does nothing; the default observer.
struct NoObserver {
  template <class S> void operator()(const Event&, std::size_t, const Ray<S>&, const InterfaceHit<S>*) const {}
};

// Run events [begin, end) of the path (end is clamped to the path's length): the one loop
// that gives Path events their meaning, for the exact tracer (trace.h), the construction kit
// (expansion.h) and the paths stage (compiler/paths/walk.h). After each event the observer is
// called as
//   observer(event, event_index, ray_after, hit_or_null)
// (hit only for Refract/Reflect) — the hook for semi-aperture tests, stop records and Fresnel
// factors. For a Record with at_hit, ray_after is the ray at the preceding interface's hit point
// (x, y on the surface, the direction after it); the walk's own ray stays at the vertex plane.
// Stops at the first event the ray cannot pass (missed surface, total internal reflection);
// checks the input direction first. Never reports Vignetted (that is a decision of the caller's
// observer).
template <class S, class Observer = NoObserver>
TraceStatus transfer(const Path& path, std::size_t begin, std::size_t end, Ray<S>& ray, const S& lambda_nm,
                     const S& zoom, Observer&& observer = {}) {
  if (!valid_direction(ray)) return {RayStatus::BadInput, -1, -1};
  InterfaceHit<S> hit;
  std::size_t hit_event = path.events.size(); // the event whose hit `hit` holds
  end = std::min(end, path.events.size());
  for (std::size_t i = begin; i < end; ++i) {
    const Event& e = path.events[i];
    const bool interface = e.kind == EventKind::Refract || e.kind == EventKind::Reflect;
    const RayStatus status = apply_event(e, ray, lambda_nm, zoom, interface ? &hit : nullptr);
    if (status != RayStatus::Ok) return {status, e.surface, int(i)};
    if (interface) hit_event = i;
    if (e.kind == EventKind::Record && e.at_hit) {
      // The path builder puts such a record right after its surface's interface event, and no
      // walk starts between the two (compiler/paths segments cut between surface passes).
      if (hit_event + 1 != i || path.events[hit_event].surface != e.surface)
        throw std::logic_error("path '" + path.name + "': the record at the hit on surface " +
                               std::to_string(e.surface + 1) + " does not follow that surface's interface event");
      Ray<S> at = ray;
      at.x = hit.surface.x;
      at.y = hit.surface.y;
      at.t_origin = 0.0;
      observer(e, i, static_cast<const Ray<S>&>(at), static_cast<const InterfaceHit<S>*>(nullptr));
      continue;
    }
    observer(e, i, ray, interface ? &hit : static_cast<const InterfaceHit<S>*>(nullptr));
  }
  return {};
}

// The whole path.
template <class S, class Observer = NoObserver>
TraceStatus transfer(const Path& path, Ray<S>& ray, const S& lambda_nm, const S& zoom, Observer&& observer = {}) {
  return transfer(path, 0, path.events.size(), ray, lambda_nm, zoom, std::forward<Observer>(observer));
}

} // namespace polyc::optics
