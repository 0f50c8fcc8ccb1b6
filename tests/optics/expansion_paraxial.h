// First-order data of an optics::Path from its degree-1 Taylor expansion (the construction kit's
// ABCD matrix): the independent check of the frontend's y–nu engine (frontend/paraxial.h), which
// is what polyc uses. The matrices come from expand_path at degree 1 about the axis; the focal
// data, principal planes and pupils from them by frontend::meridian_data.
#pragma once
#include "compiler/optics/expansion.h"
#include "compiler/optics/transfer.h"
#include "frontend/paraxial.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace polyc::optics::testing {

// The 2×2 blocks (x, dx) and (y, dy) of the path's degree-1 expansion about the axis.
inline std::array<frontend::Abcd, 2> expansion_matrices(const Path& path, double lambda_nm = kLambdaD_nm,
                                                        double zoom = 0.0) {
  ExpansionSpace space;
  space.degree = 1;
  space.lambda_nm = lambda_nm;
  space.zoom = zoom;
  const auto m = expand_path(path, space).ray.linear_part();
  return {frontend::Abcd{m[0][0], m[0][2], m[2][0], m[2][2]}, frontend::Abcd{m[1][1], m[1][3], m[3][1], m[3][3]}};
}
inline frontend::Abcd expansion_abcd_x(const Path& path, double lambda_nm = kLambdaD_nm, double zoom = 0.0) {
  return expansion_matrices(path, lambda_nm, zoom)[0];
}

// The paraxial data of the path's surfaces: the part from its first to its last surface event —
// a Refract/Reflect, or a stop pass (the plane of a pure aperture stop) — so that "first/last
// vertex" mean what they mean for a LensSystem. Leading and trailing propagation is excluded;
// the trailing distance is the sensor distance. The first stop pass is the stop.
inline frontend::FirstOrderData expansion_paraxial_data(const Path& path, double lambda_nm = kLambdaD_nm,
                                                        double zoom = 0.0) {
  auto is_surface = [](const Event& e) {
    return e.kind == EventKind::Refract || e.kind == EventKind::Reflect || is_stop_pass(e);
  };
  auto slice = [&](std::size_t begin, std::size_t end) {
    Path p;
    p.name = path.name;
    p.events.assign(path.events.begin() + long(begin), path.events.begin() + long(end));
    return p;
  };
  std::size_t first = path.events.size(), last = 0;
  for (std::size_t i = 0; i < path.events.size(); ++i)
    if (is_surface(path.events[i])) {
      first = std::min(first, i);
      last = i;
    }
  if (first == path.events.size()) throw ExpansionError("path '" + path.name + "' has no surface");

  frontend::FirstOrderData p;
  p.lambda_nm = lambda_nm;
  for (std::size_t i = first; i <= last; ++i)
    if (!is_stop_pass(path.events[i])) {
      p.n_object = index_of(path.events[i].before, lambda_nm);
      break;
    }
  for (std::size_t i = last + 1; i-- > first;)
    if (!is_stop_pass(path.events[i])) {
      const Event& e = path.events[i];
      p.n_image = index_of(e.kind == EventKind::Reflect ? e.before : e.after, lambda_nm);
      break;
    }
  for (std::size_t i = first; i <= last; ++i)
    if (path.events[i].kind == EventKind::Propagate) p.total_track += distance_of(path.events[i], zoom);
  for (std::size_t i = last + 1; i < path.events.size(); ++i)
    if (path.events[i].kind == EventKind::Propagate) p.sensor_distance += distance_of(path.events[i], zoom);
  std::size_t stop = 0;
  for (std::size_t i = first; i <= last && !p.has_stop; ++i)
    if (is_stop_pass(path.events[i])) {
      p.has_stop = true;
      p.stop_radius = path.events[i].semi_aperture;
      // A stop that is a surface is recorded after its interface event (at the hit): the stop's
      // plane is where that event starts, so its refraction belongs to the part behind it.
      stop = path.events[i].at_hit ? i - 1 : i;
    }
  const auto whole = expansion_matrices(slice(first, last + 1), lambda_nm, zoom);
  std::array<frontend::Abcd, 2> front{}, rear{};
  if (p.has_stop) {
    front = expansion_matrices(slice(first, stop), lambda_nm, zoom);
    rear = expansion_matrices(slice(stop, last + 1), lambda_nm, zoom);
  }
  for (int k = 0; k < 2; ++k)
    (k == 0 ? p.x : p.y) = frontend::meridian_data(whole[size_t(k)], p.has_stop ? &front[size_t(k)] : nullptr,
                                                   p.has_stop ? &rear[size_t(k)] : nullptr, p.stop_radius, p.n_object,
                                                   p.n_image);
  auto differ = [](double a, double b) { return std::abs(a - b) > 1e-9 * (1.0 + std::abs(a) + std::abs(b)); };
  p.anamorphic = differ(p.x.matrix.a, p.y.matrix.a) || differ(p.x.matrix.b, p.y.matrix.b) ||
                 differ(p.x.matrix.c, p.y.matrix.c) || differ(p.x.matrix.d, p.y.matrix.d);
  return p;
}

} // namespace polyc::optics::testing
