// Test fixture: tiny hand-built paths (one interface, then a propagation) for the extremes.
#pragma once
#include "compiler/optics/path.h"
#include "frontend/dispersion.h"

#include <memory>

namespace polyc::numerics {

inline Dispersion constant_index(double n) {
  Dispersion d;
  d.n_const = n;
  return d;
}

// Refract (or reflect) at one surface from index n1 into n2, then propagate `distance`.
struct OneSurface {
  std::unique_ptr<Dispersion> before, after;
  optics::Path path;
};

inline OneSurface one_surface(optics::Shape shape, double radius, double n1, double n2, double semi_aperture = 0,
                              double distance = 10, optics::EventKind kind = optics::EventKind::Refract) {
  OneSurface s;
  s.before = std::make_unique<Dispersion>(constant_index(n1));
  s.after = std::make_unique<Dispersion>(constant_index(n2));
  optics::Event e;
  e.kind = kind;
  e.surface = 0;
  e.shape = shape;
  e.radius = radius;
  e.semi_aperture = semi_aperture;
  e.before = s.before.get();
  e.after = kind == optics::EventKind::Reflect ? s.before.get() : s.after.get();
  s.path.events.push_back(e);
  optics::Event p;
  p.kind = optics::EventKind::Propagate;
  p.surface = 0;
  p.distance = kind == optics::EventKind::Reflect ? -distance : distance;
  s.path.events.push_back(p);
  return s;
}

} // namespace polyc::numerics
