// Polynomial vs exact trace on the tessar, set up like the paper's Figs. 5–6: objects 1500 mm in
// front of the entrance pupil with a 600 mm field diagonal, imaged on the paraxially conjugate
// plane. Rays are given at the first vertex plane (what `polyc eval` takes). Shared by the
// accuracy tests and the docs/accuracy.md report generator.
#pragma once
#include "compiler/optics/expansion.h"
#include "compiler/optics/trace.h"
#include "tests/optics/expansion_paraxial.h"
#include "tests/optics/tessar.h"

#include <cmath>
#include <vector>

namespace polyc::optics::testing {

struct AccuracySetup {
  TessarPath tessar;           // the lens, ending at the conjugate image plane
  double entrance_pupil = 0;   // z of the entrance pupil relative to the first vertex
  double pupil_radius = 0;     // its paraxial radius
  double object_z = 0;         // z of the object plane
  double image_distance = 0;   // last vertex → image plane
  double field_radius = 300.0; // half the 600 mm field diagonal
  double object_distance = 1500.0;
};

inline AccuracySetup accuracy_setup() {
  AccuracySetup s;
  s.tessar = tessar_path(false);
  const frontend::FirstOrderData p = expansion_paraxial_data(s.tessar.path);
  s.entrance_pupil = p.x.entrance_pupil;
  s.pupil_radius = p.x.entrance_pupil_radius;
  s.object_z = s.entrance_pupil - s.object_distance;
  // Image distance for an object at distance d in front of the first vertex: the transfer
  // P(s) M P(d) has b = 0, so s = −(a d + b) / (c d + d_).
  const frontend::Abcd& m = p.x.matrix;
  const double d = -s.object_z;
  s.image_distance = -(m.a * d + m.b) / (m.c * d + m.d);
  Event prop;
  prop.kind = EventKind::Propagate;
  prop.surface = kTessarSurfaces - 1;
  prop.distance = s.image_distance;
  s.tessar.path.events.push_back(prop);
  Event image;
  image.kind = EventKind::Record;
  image.label = "image";
  image.surface = kTessarSurfaces;
  s.tessar.path.events.push_back(image);
  return s;
}

// The ray at the first vertex plane from object point (ox, oy) towards pupil point (px, py).
inline Ray<double> object_to_pupil_ray(const AccuracySetup& s, double ox, double oy, double px, double py) {
  const double ex = px - ox, ey = py - oy, ez = s.entrance_pupil - s.object_z;
  const double len = std::sqrt(ex * ex + ey * ey + ez * ez);
  const double dx = ex / len, dy = ey / len, dz = ez / len;
  const double t = (0.0 - s.object_z) / dz;
  return {ox + t * dx, oy + t * dy, dx, dy, +1};
}

struct ErrorStats {
  int rays = 0;
  double max_position = 0, rms_position = 0;   // mm, |(x, y)| at the image plane
  double max_direction = 0, rms_direction = 0; // |(dx, dy)|
};

// Compare a polynomial (over unnormalized x, y, dx, dy at the axis) with the exact tracer on
// rays whose exact trace reaches the end (vignetted ones included unless only_unvignetted).
inline ErrorStats compare(const AccuracySetup& s, const poly::TpsSystem& poly, const std::vector<Ray<double>>& rays,
                          bool only_unvignetted) {
  ErrorStats e;
  double sum_p = 0, sum_d = 0;
  for (const Ray<double>& r : rays) {
    const TraceResult exact = trace(s.tessar.path, r, kLambdaD_nm);
    if (exact.status.status != RayStatus::Ok && (only_unvignetted || exact.status.status != RayStatus::Vignetted))
      continue;
    const double u[4] = {r.x, r.y, r.dx, r.dy};
    const double ep = std::hypot(poly[0].evaluate(u) - exact.ray.x, poly[1].evaluate(u) - exact.ray.y);
    const double ed = std::hypot(poly[2].evaluate(u) - exact.ray.dx, poly[3].evaluate(u) - exact.ray.dy);
    e.max_position = std::max(e.max_position, ep);
    e.max_direction = std::max(e.max_direction, ed);
    sum_p += ep * ep;
    sum_d += ed * ed;
    ++e.rays;
  }
  if (e.rays) {
    e.rms_position = std::sqrt(sum_p / e.rays);
    e.rms_direction = std::sqrt(sum_d / e.rays);
  }
  return e;
}

// Paper Fig. 5: object points along x (y = 0) × entrance-pupil points along x.
inline std::vector<Ray<double>> meridional_cut(const AccuracySetup& s, int n = 61) {
  std::vector<Ray<double>> rays;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double ox = s.field_radius * (2.0 * i / (n - 1) - 1.0);
      const double px = s.pupil_radius * (2.0 * j / (n - 1) - 1.0);
      rays.push_back(object_to_pupil_ray(s, ox, 0.0, px, 0.0));
    }
  return rays;
}

// A ray of the domain with where it came from: object radius (mm) and pupil radius (fraction).
struct DomainRay {
  Ray<double> ray;
  double field = 0, pupil = 0;
};

// The whole plausible domain: object points over the field disk × points over the pupil disk
// (polar grids, rims included); compare() with only_unvignetted keeps the rays that pass every
// semi-aperture.
inline std::vector<DomainRay> domain_rays(const AccuracySetup& s, int field_rings = 8, int pupil_rings = 8) {
  std::vector<DomainRay> rays;
  auto disk = [](int rings, double radius) {
    std::vector<std::pair<double, double>> pts{{0.0, 0.0}};
    for (int r = 1; r <= rings; ++r) {
      const double rho = radius * r / rings;
      const int spokes = 6 * r;
      for (int k = 0; k < spokes; ++k) {
        const double phi = 2.0 * M_PI * (k + 0.5 * (r % 2)) / spokes;
        pts.push_back({rho * std::cos(phi), rho * std::sin(phi)});
      }
    }
    return pts;
  };
  for (const auto& o : disk(field_rings, s.field_radius))
    for (const auto& p : disk(pupil_rings, s.pupil_radius))
      rays.push_back({object_to_pupil_ray(s, o.first, o.second, p.first, p.second), std::hypot(o.first, o.second),
                      std::hypot(p.first, p.second) / s.pupil_radius});
  return rays;
}

inline std::vector<Ray<double>> full_domain(const AccuracySetup& s, int field_rings = 8, int pupil_rings = 8) {
  std::vector<Ray<double>> rays;
  for (const DomainRay& d : domain_rays(s, field_rings, pupil_rings)) rays.push_back(d.ray);
  return rays;
}

inline poly::TpsSystem tessar_polynomial(const AccuracySetup& s, int degree) {
  ExpansionSpace space;
  space.degree = degree;
  return expand_path(s.tessar.path, space).ray;
}

} // namespace polyc::optics::testing
