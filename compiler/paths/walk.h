// Following a light path (or a piece of one) for any scalar type: the optics core's transfer loop
// with an observer that adds what the paths stage needs — the stop passes it records, the Fresnel
// transmittance product and (S = double) the first vignetting. S = double is the exact
// reference, S = Tps yields the expansion of every output.
#pragma once

#include "compiler/optics/transfer.h"
#include "compiler/paths/fresnel.h"
#include "compiler/paths/light_paths.h"

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace polyc::paths {

template <class S> struct StopPass { S x, y; };

// A test of whether the ray is lost at one surface (WalkOptions::validity). The series of a path
// do not know where the exact ray ends; these outputs let the renderer clip where it would.
//  Aperture: (x² + y²)/r² at the hit of a surface with a clear semi-aperture r; > 1: outside it.
//  Domain:   c² ρ² at the hit of a curved surface (c = 1/R, ρ² = x² + y² over its curved
//            directions); > 1: past the rim of the surface's sheet, where the exact ray misses it
//            (optics::intersect_quadric: no root, or the hit on the far half).
//  Radicand: 1 − (n1/n2)²(1 − cos²θ) of a refraction into a lower index; < 0: total internal
//            reflection (the refracted direction's square root has no real value).
//  Order:    t_hit − t_light (mm along the ray from the plane point): the hit lies behind where
//            the light is (< 0) where surfaces overlap at the ray's height; the exact tracer misses
//            the surface there (optics::forward_of).
enum class ValidityKind { Aperture, Domain, Radicand, Order };
template <class S> struct ValidityValue {
  ValidityKind kind;
  int surface; // 0-based
  S value;
};

// The output names of validity values in path order: "aperture<K>_<n>", "domain<K>_<n>",
// "radicand<K>_<n>", K the
// 1-based surface, n counting that surface's passes of the kind (a ghost meets a surface up to 3
// times).
template <class S> std::vector<std::string> validity_names(const std::vector<ValidityValue<S>>& values) {
  std::vector<std::string> names;
  for (std::size_t k = 0; k < values.size(); ++k) {
    int n = 1;
    for (std::size_t q = 0; q < k; ++q) n += values[q].kind == values[k].kind && values[q].surface == values[k].surface;
    const ValidityKind kind = values[k].kind;
    names.push_back(std::string(kind == ValidityKind::Aperture ? "aperture"
                                : kind == ValidityKind::Domain ? "domain"
                                : kind == ValidityKind::Order  ? "order"
                                                               : "radicand") +
                    std::to_string(values[k].surface + 1) + "_" + std::to_string(n));
  }
  return names;
}

// The ray plus what was accumulated on the way. The sensor outputs are the final ray itself
// (every path ends at the sensor plane).
template <class S> struct PathState {
  optics::Ray<S> ray;
  S transmittance = 1.0;
  std::vector<StopPass<S>> stops;         // in the order they are passed
  std::vector<S> reflections;             // WalkOptions::split_reflections: cos of incidence at each reflection
  std::vector<ValidityValue<S>> validity; // WalkOptions::validity, in path order
  // Where the light is on the ray's line (WalkOptions::validity): the signed path length from the
  // plane point, as a series (the optics core keeps only its value, Ray::t_origin); unknown at
  // the entrance plane, where the ray is a given line.
  S light_t = 0.0;
  bool light_known = false;
};

// The coating of an interface event, for the Fresnel code.
inline CoatingLayer coating_of(const optics::Event& e) {
  return CoatingLayer{e.coated, e.coating_index, e.coating_design_nm, &e.coating_layers};
}

// n(λ) of the media of a lens, computed once per expansion (with λ a series, each index is a
// few divisions and a square root of series); read-only, so threads may share it.
template <class S> class IndexTable {
public:
  void add(const Dispersion* medium, const S& lambda_nm) {
    if (!find(medium)) entries_.push_back({medium, optics::index_of(medium, lambda_nm)});
  }
  const S* find(const Dispersion* medium) const {
    for (const auto& [m, n] : entries_)
      if (m == medium) return &n;
    return nullptr;
  }

private:
  std::vector<std::pair<const Dispersion*, S>> entries_;
};

template <class S> S index_for(const Dispersion* medium, const S& lambda_nm, const IndexTable<S>* table) {
  if (table)
    if (const S* n = table->find(medium)) return *n;
  return optics::index_of(medium, lambda_nm);
}

// The Fresnel factor of one interface event given the angles the optics core reports:
// 1 - R for a refraction, R (against the medium beyond) for a reflection.
template <class S>
S fresnel_factor(const optics::Event& e, const Dispersion* beyond, const optics::InterfaceHit<S>& hit,
                 const S& lambda_nm, const IndexTable<S>* indices = nullptr) {
  const S n1 = index_for(e.before, lambda_nm, indices);
  if (e.kind == optics::EventKind::Reflect) {
    const S n2 = index_for(beyond, lambda_nm, indices);
    return reflectance(hit.cos_incidence, n1, n2, coating_of(e), lambda_nm);
  }
  const S n2 = index_for(e.after, lambda_nm, indices);
  return 1.0 - reflectance(hit.cos_incidence, n1, n2, coating_of(e), lambda_nm);
}

struct WalkOptions {
  bool transmittance = true; // accumulate the Fresnel product
  bool stops = true;         // record the stop passes
  // Reflections do not enter the product; their cosines of incidence are recorded instead (the
  // host evaluates the reflectance, e.g. of a multi-layer coating, from them).
  bool split_reflections = false;
  // Record the ValidityValues at the surfaces listed (0-based; nullptr: every surface): an
  // aperture value at each hit with a clear semi-aperture, a radicand at each refraction into a
  // lower index (at 550 nm: that is where TIR can happen).
  // A domain value at each curved hit (spheres, cylinders) too; the semi-aperture values only
  // with validity_apertures.
  bool validity = false, validity_apertures = true;
  const std::vector<int>* validity_surfaces = nullptr;
};

// What went wrong on the way, plus (S = double) the first semi-aperture the ray passed outside.
struct WalkStatus {
  optics::TraceStatus fatal;     // missed, TIR, bad input: the state is then incomplete
  optics::TraceStatus vignetted; // first vignetting (only computed for S = double)
  bool ok() const { return fatal.ok(); }
};

// What the paths stage adds to optics::transfer's loop, as its observer: the first semi-aperture
// the ray passes outside (S = double only, the exact tracer's rule: the series have no
// apertures), the stop passes and the Fresnel product.
template <class S> class WalkObserver {
public:
  WalkObserver(const LightPath& segment, PathState<S>& state, const S& lambda_nm, const WalkOptions& options,
               const IndexTable<S>* indices, optics::TraceStatus& vignetted)
      : segment_(segment), state_(state), lambda_nm_(lambda_nm), options_(options), indices_(indices),
        vignetted_(vignetted) {}

  void operator()(const optics::Event& e, std::size_t i, const optics::Ray<S>& ray,
                  const optics::InterfaceHit<S>* hit) {
    if (options_.validity) follow_light(e, ray, hit);
    if constexpr (std::is_same_v<S, double>) {
      if (vignetted_.ok() && optics::outside_semi_aperture(segment_.path, i, ray, hit))
        vignetted_ = {optics::RayStatus::Vignetted, e.surface, int(i)};
    }
    if (options_.stops && optics::is_stop_pass(e)) state_.stops.push_back({ray.x, ray.y});
    if (hit && options_.validity && tested(e.surface)) add_validity(e, i, *hit);
    if (hit && options_.transmittance) {
      if (options_.split_reflections && e.kind == optics::EventKind::Reflect)
        state_.reflections.push_back(hit->cos_incidence);
      else
        state_.transmittance = state_.transmittance * fresnel_factor(e, segment_.beyond[i], *hit, lambda_nm_, indices_);
    }
  }

private:
  bool tested(int surface) const {
    if (!options_.validity_surfaces) return true;
    for (int k : *options_.validity_surfaces)
      if (k == surface) return true;
    return false;
  }

  // Before an interface event's other validity values: its order value, then the light moves to
  // the hit; a flight moves the plane point.
  void follow_light(const optics::Event& e, const optics::Ray<S>& ray, const optics::InterfaceHit<S>* hit) {
    if (e.kind == optics::EventKind::Propagate) {
      if (e.distance_t1 != 0.0 || e.distance_t2 != 0.0) state_.light_known = false; // a zoom series: not followed
      else if (state_.light_known) state_.light_t = state_.light_t - e.distance / optics::direction_z(ray);
      return;
    }
    if (!hit) return;
    if (state_.light_known && tested(e.surface))
      state_.validity.push_back({ValidityKind::Order, e.surface, hit->surface.t - state_.light_t});
    const optics::SurfaceGeometry g = optics::geometry_of(e);
    state_.light_t = g.flat() ? S(0.0) : hit->surface.z / optics::direction_z(ray);
    state_.light_known = true;
  }

  void add_validity(const optics::Event& e, std::size_t i, const optics::InterfaceHit<S>& hit) {
    (void)i;
    if (e.semi_aperture > 0.0 && options_.validity_apertures) {
      const double r2 = e.semi_aperture * e.semi_aperture;
      state_.validity.push_back(
          {ValidityKind::Aperture, e.surface, (hit.surface.x * hit.surface.x + hit.surface.y * hit.surface.y) / r2});
    }
    const optics::SurfaceGeometry g = optics::geometry_of(e);
    if (g.curvature != 0.0 && g.kappa == 1.0 && e.kind != optics::EventKind::Record) {
      const S rho2 = g.curved_x && g.curved_y ? hit.surface.x * hit.surface.x + hit.surface.y * hit.surface.y
                     : g.curved_x             ? hit.surface.x * hit.surface.x
                                              : hit.surface.y * hit.surface.y;
      state_.validity.push_back({ValidityKind::Domain, e.surface, (g.curvature * g.curvature) * rho2});
    }
    if (e.kind == optics::EventKind::Refract && e.before != e.after &&
        optics::index_of(e.before, 550.0) > optics::index_of(e.after, 550.0)) {
      const S eta = index_for(e.before, lambda_nm_, indices_) / index_for(e.after, lambda_nm_, indices_);
      const S c = hit.cos_incidence;
      state_.validity.push_back({ValidityKind::Radicand, e.surface, 1.0 - eta * eta * (1.0 - c * c)});
    }
  }

  const LightPath& segment_;
  PathState<S>& state_;
  const S& lambda_nm_;
  const WalkOptions& options_;
  const IndexTable<S>* indices_;
  optics::TraceStatus& vignetted_;
};

// Walk events [begin, end) of `segment`, updating `state`: optics::transfer with a WalkObserver.
template <class S>
WalkStatus walk(const LightPath& segment, std::size_t begin, std::size_t end, PathState<S>& state, const S& lambda_nm,
                const S& zoom, const WalkOptions& options = {}, const IndexTable<S>* indices = nullptr) {
  WalkStatus status;
  status.fatal = optics::transfer(segment.path, begin, end, state.ray, lambda_nm, zoom,
                                  WalkObserver<S>(segment, state, lambda_nm, options, indices, status.vignetted));
  return status;
}

template <class S>
WalkStatus walk(const LightPath& path, PathState<S>& state, const S& lambda_nm, const S& zoom,
                const WalkOptions& options = {}, const IndexTable<S>* indices = nullptr) {
  return walk(path, 0, path.path.events.size(), state, lambda_nm, zoom, options, indices);
}

} // namespace polyc::paths
