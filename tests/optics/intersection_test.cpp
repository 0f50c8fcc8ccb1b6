// The exact tracer's intersection and direction rules (docs/optics.md): an asphere's Newton hit
// never reports a false miss inside the clear aperture; every hit is the first one forward of where
// the light is, within the surface's domain; every aperture, a curved stop's included, is tested at
// the hit point; a refraction that turns the ray back stops there as `backward:K`; TIR is `tir:K`.
#include "compiler/optics/surface_intersection.h"
#include "compiler/optics/trace.h"
#include "compiler/optics/transfer.h"
#include "compiler/paths/light_paths.h"
#include "compiler/paths/walk.h"
#include "frontend/load.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <random>
#include <vector>

using namespace polyc;
using namespace polyc::optics;

namespace {

Dispersion constant_index(double n) {
  Dispersion d;
  d.n_const = n;
  return d;
}

// Independent root finder for the asphere: the sag written out here, f(t) = t dz − sag(s(t))
// sampled on [t_lo, t_hi] and the first sign change inside the clear aperture refined by
// bisection. No Newton, no start from the conic.
struct TestAsphere {
  double radius, conic;
  std::array<double, 4> a;
  std::optional<double> sag(double s) const {
    const double c = 1.0 / radius, q = 1.0 - (1.0 + conic) * c * c * s;
    if (q < 0) return std::nullopt;
    return c * s / (1.0 + std::sqrt(q)) + a[0] * s * s + a[1] * s * s * s + a[2] * s * s * s * s +
           a[3] * s * s * s * s * s;
  }
  // f along the ray; empty outside the aperture or the conic's domain.
  std::optional<double> f(const Ray<double>& r, double aperture, double t) const {
    const double x = r.x + t * r.dx, y = r.y + t * r.dy, s = x * x + y * y;
    if (s > aperture * aperture) return std::nullopt;
    const auto z = sag(s);
    if (!z) return std::nullopt;
    return t * direction_z(r) - *z;
  }
  // A crossing in [a, b] (f changes sign between the ends), refined by bisection.
  std::optional<double> bisect(const Ray<double>& r, double aperture, double a, double b) const {
    const auto fa = f(r, aperture, a), fb = f(r, aperture, b);
    if (!fa || !fb) return std::nullopt;
    if (*fa == 0.0) return a;
    if ((*fa > 0) == (*fb > 0)) return std::nullopt;
    for (int k = 0; k < 200; ++k) {
      const double m = 0.5 * (a + b);
      if (m == a || m == b) break;
      const auto fm = f(r, aperture, m);
      if (!fm) return std::nullopt;
      ((*fm > 0) == (*fa > 0) ? a : b) = m;
    }
    return 0.5 * (a + b);
  }
  // The first crossing in [t_lo, t_hi] inside the aperture (a ray whose light is at t_lo).
  std::optional<double> first_root(const Ray<double>& r, double aperture, double t_lo, double t_hi) const {
    const int n = 400;
    for (int i = 0; i < n; ++i)
      if (const auto t = bisect(r, aperture, t_lo + (t_hi - t_lo) * i / n, t_lo + (t_hi - t_lo) * (i + 1) / n))
        return t;
    return std::nullopt;
  }
  // The crossing nearest the vertex plane, |t| ≤ span (an input ray given at the plane: the tracer's
  // choice when the light's position is not known), scanning outwards from t = 0.
  std::optional<double> nearest_root(const Ray<double>& r, double aperture, double span) const {
    const int n = 200;
    const double h = span / n;
    for (int i = 0; i < n; ++i) {
      const auto ahead = bisect(r, aperture, i * h, (i + 1) * h), behind = bisect(r, aperture, -(i + 1) * h, -i * h);
      if (ahead && behind) return std::abs(*ahead) <= std::abs(*behind) ? ahead : behind;
      if (ahead) return ahead;
      if (behind) return behind;
    }
    return std::nullopt;
  }
};

struct MissCount {
  int rays = 0, posed = 0, false_misses = 0, wrong_root = 0;
};

// Rays at the vertex plane against one asphere: for every ray that the independent root finder
// says meets the surface inside `aperture`, the tracer must report Ok at that same root.
MissCount count_false_misses(const TestAsphere& s, double aperture, int rays, std::uint32_t seed, double height_lo,
                             double height_hi, double max_angle_sine) {
  Event e;
  e.kind = EventKind::Refract;
  e.shape = Shape::Asphere;
  e.radius = s.radius;
  e.asphere.conic = s.conic;
  e.asphere.a = s.a;
  const SurfaceGeometry g = geometry_of(e);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  MissCount m;
  const double span = 2.0 * std::abs(s.radius) + 2.0 * aperture;
  for (int i = 0; i < rays; ++i) {
    const double h = height_lo + (height_hi - height_lo) * std::sqrt(u(rng)), phi = 2 * M_PI * u(rng);
    const double a = max_angle_sine * std::sqrt(u(rng)), psi = 2 * M_PI * u(rng);
    const Ray<double> r{h * std::cos(phi), h * std::sin(phi), a * std::cos(psi), a * std::sin(psi), +1};
    ++m.rays;
    const auto root = s.nearest_root(r, aperture, span);
    if (!root) continue;
    ++m.posed;
    SurfaceHit<double> hit;
    if (intersect_asphere(g, r, direction_z(r), hit) != HitStatus::Ok) {
      ++m.false_misses;
      continue;
    }
    // On the surface, and no farther from the plane than the scan's crossing (a nearer one is a
    // double crossing between two samples).
    const double hs = hit.x * hit.x + hit.y * hit.y, residual = std::abs(hit.z - s.sag(hs).value_or(1e300));
    if (residual > 1e-9 * (1.0 + std::abs(hit.z)) || std::abs(hit.t) > std::abs(*root) + 1e-9 * (1.0 + std::abs(*root)))
      ++m.wrong_root;
  }
  return m;
}

// An independent absolute-coordinate tracer for spheres (x, z plane): the first root forward of
// the current point on the vertex hemisphere; Snell with the normal facing the ray.
struct Tracer2d {
  double x, z, dx, dz;
  std::optional<std::array<double, 2>> sphere(double z_vertex, double radius) {
    const double cz = z_vertex + radius, ox = x, oz = z - cz;
    const double b = ox * dx + oz * dz, q = ox * ox + oz * oz - radius * radius, disc = b * b - q;
    if (disc < 0) return std::nullopt;
    for (double t : {-b - std::sqrt(disc), -b + std::sqrt(disc)}) {
      const double hx = x + t * dx, hz = z + t * dz;
      if (t > 1e-12 && (hz - cz) * (radius > 0 ? 1 : -1) < 0) return std::array<double, 2>{hx, hz};
    }
    return std::nullopt;
  }
  bool refract(double z_vertex, double radius, double n1, double n2) {
    const auto h = sphere(z_vertex, radius);
    if (!h) return false;
    double nx = -(*h)[0], nz = z_vertex + radius - (*h)[1];
    const double len = std::hypot(nx, nz);
    nx /= len;
    nz /= len;
    if (nx * dx + nz * dz > 0) nx = -nx, nz = -nz; // face the ray
    const double cosi = -(nx * dx + nz * dz), eta = n1 / n2, k = 1 - eta * eta * (1 - cosi * cosi);
    if (k < 0) return false;
    x = (*h)[0];
    z = (*h)[1];
    const double a = eta * cosi - std::sqrt(k);
    dx = eta * dx + a * nx;
    dz = eta * dz + a * nz;
    return true;
  }
};

Event refract(int surface, double radius, const Dispersion* before, const Dispersion* after, double semi = 0.0) {
  Event e;
  e.kind = EventKind::Refract;
  e.surface = surface;
  e.shape = radius == 0.0 ? Shape::Flat : Shape::Spherical;
  e.radius = radius;
  e.before = before;
  e.after = after;
  e.semi_aperture = semi;
  return e;
}
Event propagate(int surface, double distance) {
  Event e;
  e.kind = EventKind::Propagate;
  e.surface = surface;
  e.distance = distance;
  return e;
}

} // namespace

// 6 surfaces x 5 ray families x 4000 rays (120 000 Newton solves plus the independent bisection:
// about 0.3 s in release, a few seconds under ASan). Before the fix the Newton stopping test
// (|step| ≤ 4e-16 |t|) failed on rounding noise for 0.3–1.3 % of such rays (measured over 10^7 rays
// per surface: sphere R 40 + a4 1e-9, |d| ≤ 0.3: 0.34 %; the same with |d| ≤ 0.9: 1.30 %).
TEST_CASE("asphere: no false misses inside the clear aperture", "[asphere][intersection]") {
  struct Case {
    const char* name;
    TestAsphere s;
    double aperture;
  };
  const std::vector<Case> cases = {
      {"sphere R 40 + a4 1e-9", {40.0, 0.0, {1e-9, 0, 0, 0}}, 30.0},
      {"sphere R -25 + a4 1e-9", {-25.0, 0.0, {1e-9, 0, 0, 0}}, 20.0},
      {"conic R 40 k -0.7, four terms", {40.0, -0.7, {2e-5, -3e-8, 4e-11, -1e-14}}, 25.0},
      {"strong: R 12 k -2, a4 4e-4", {12.0, -2.0, {4e-4, -1.4e-5, 2.7e-7, -2.7e-9}}, 6.0},
      {"strong: R -19.386 (fisheye surface 8)",
       {-19.386, 0.0, {9.4784e-05, -5.6706e-07, 3.1435e-09, -5.8172e-12}},
       9.0},
      {"R 17.746 (fisheye surface 11)", {17.746, 0.0, {0.00038524, -1.3527e-05, 2.3317e-07, -1.7242e-09}}, 6.0},
  };
  // POLYC_INTERSECTION_RAYS=N raises the count per family for a one-off measurement.
  const char* env = std::getenv("POLYC_INTERSECTION_RAYS");
  const int n = env ? std::max(1, std::atoi(env)) : 4000;
  std::uint32_t seed = 1;
  for (const Case& c : cases) {
    INFO(c.name);
    const double ap = c.aperture;
    // whole aperture, near the axis, on the axis (heights below 1e-9 mm), near the rim, grazing
    const std::array<std::array<double, 3>, 5> families{
        {{0.0, ap, 0.3}, {0.0, 1e-3, 0.2}, {0.0, 1e-9, 0.5}, {0.97 * ap, ap, 0.4}, {0.0, ap, 0.95}}};
    for (const auto& f : families) {
      const MissCount m = count_false_misses(c.s, ap, n, seed++, f[0], f[1], f[2]);
      INFO("heights " << f[0] << ".." << f[1] << ", |d| ≤ " << f[2] << ": " << m.posed << " of " << m.rays
                      << " rays meet the surface");
      CHECK(m.false_misses == 0);
      CHECK(m.wrong_root == 0);
      if (f[2] <= 0.5) CHECK(m.posed > n / 3); // the family really exercises the surface
    }
  }
}

// The bundled aspheric lens: random rays over the front element, traced by the image path. A ray
// reported missed:K at an asphere must really have no crossing of surface K inside its semi-aperture
// forward of where the light is (checked by the independent bisection from the ray left at K).
// 20 000 rays: about 0.1 s in release.
TEST_CASE("fisheye with four aspheres: no false missed:K", "[asphere][intersection][lenses]") {
  const LensFile file = frontend::load_lens(std::string(POLYC_SOURCE_DIR) + "/lenses/fisheye-aspherical.lens");
  const paths::LightPath light = paths::image_path(file.lens, {});
  const Path& path = light.path;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int reached_asphere = 0, missed_at_asphere = 0, false_misses = 0;
  for (int i = 0; i < 20000; ++i) {
    // Over the front element, aimed inwards (as the fisheye's field comes in), with some scatter.
    const double x = 22 * u(rng), y = 22 * u(rng), a = 0.9 * (0.5 + 0.5 * u(rng));
    Ray<double> r{x, y, -a * x / 22 + 0.1 * u(rng), -a * y / 22 + 0.1 * u(rng), +1};
    if (r.x * r.x + r.y * r.y > 22 * 22 || r.dx * r.dx + r.dy * r.dy >= 0.95) continue;
    bool reached = false;
    auto observer = [&](const Event& e, std::size_t, const Ray<double>&, const InterfaceHit<double>*) {
      if (e.shape == Shape::Asphere) reached = true;
    };
    const TraceStatus st = transfer(path, r, kLambdaD_nm, 0.0, observer);
    reached_asphere += reached ? 1 : 0;
    if (st.status != RayStatus::Missed) continue;
    const Event& e = path.events[std::size_t(st.event)];
    if (e.shape != Shape::Asphere) continue;
    ++missed_at_asphere;
    const TestAsphere s{e.radius, e.asphere.conic, e.asphere.a};
    const double t_lo = std::isfinite(r.t_origin) ? r.t_origin : -60.0;
    if (s.first_root(r, e.semi_aperture, t_lo, t_lo + 120.0)) ++false_misses;
  }
  INFO(reached_asphere << " rays reached an asphere, " << missed_at_asphere << " reported missed at one");
  CHECK(reached_asphere > 1000);
  CHECK(false_misses == 0);
}

// Glass 1.5 -> air at the sphere R 40 (surface 1), then 0.8 mm to the concave sphere R -18
// (surface 2). The ray leaves surface 1 at x = -18.643, z = 4.610, beyond the rim of surface 2's
// hemisphere (|R| = 18), and runs on outwards: it never meets surface 2. The line extended
// backwards does, at x = -17.302, z = -12.236, 16.9 mm behind the light — the root nearer the
// vertex-plane point, which the tracer used to take (and trace on, refracted there).
TEST_CASE("no intersection behind the light: the ray past a sphere's rim misses it", "[trace][intersection]") {
  const Dispersion glass = constant_index(1.5);
  Path path;
  path.events = {refract(0, 40.0, &glass, nullptr), propagate(0, 0.8), refract(1, -18.0, nullptr, &glass),
                 propagate(1, 5.0)};
  const Ray<double> in{-19.2, 0.0, 0.12, 0.0, +1};
  Tracer2d ref{in.x, 0.0, in.dx, std::sqrt(1 - in.dx * in.dx)};
  REQUIRE(ref.refract(0.0, 40.0, 1.5, 1.0));
  CHECK(ref.x == Approx(-18.642765).margin(1e-6));
  CHECK(ref.z == Approx(4.610068).margin(1e-6));
  CHECK_FALSE(ref.sphere(0.8, -18.0)); // no forward hit on surface 2's hemisphere
  std::vector<double> hit_x;
  Ray<double> r = in;
  const TraceStatus st = transfer(path, r, kLambdaD_nm, 0.0,
                                  [&](const Event&, std::size_t, const Ray<double>&, const InterfaceHit<double>* hit) {
    if (hit) hit_x.push_back(hit->surface.x);
  });
  CHECK(to_string(st) == "missed:2");
  REQUIRE(hit_x.size() == 1);
  CHECK(hit_x[0] == Approx(ref.x).margin(1e-9));
  // The ray left at surface 2's vertex plane knows where the light is: 3.822 mm further on.
  CHECK(r.t_origin == Approx((ref.z - 0.8) / ref.dz).margin(1e-9));
  CHECK(r.t_origin == Approx(3.822117).margin(1e-6));
  SurfaceGeometry g;
  g.curvature = 1.0 / -18.0;
  SurfaceHit<double> h;
  Ray<double> line = r;
  line.t_origin = -std::numeric_limits<double>::infinity(); // as an input ray: the whole line
  REQUIRE(intersect_quadric(g, line, direction_z(line), h) == HitStatus::Ok);
  CHECK(h.x == Approx(-17.301953).margin(1e-6)); // the root behind the light
  CHECK(to_string(trace(path, in, kLambdaD_nm).status) == "missed:2");
}

// The light between the two roots of a sphere's vertex hemisphere (a steep ray at x = -7.66,
// dz = 0.061, 23.5 mm on from the vertex-plane point of the sphere R 25): of the two roots, at
// x = -8.264 behind the light (the one nearer the vertex plane) and x = 11.088 ahead, the hit is
// the one ahead; with the light past both there is none.
TEST_CASE("the intersection is the first root forward of the light", "[trace][intersection]") {
  const double px = -7.658738348923472, pz = 2.1025689805012346, ddx = 0.998121469128384;
  const double ddz = std::sqrt(1 - ddx * ddx), ahead = (pz - 0.66) / ddz;
  SurfaceGeometry g;
  g.curvature = 1.0 / 25.0;
  Ray<double> at_vertex{px - ahead * ddx, 0.0, ddx, 0.0, +1};
  at_vertex.t_origin = ahead;
  Tracer2d ref{px, pz, ddx, ddz};
  const auto forward = ref.sphere(0.66, 25.0);
  REQUIRE(forward);
  CHECK((*forward)[0] == Approx(11.087728).margin(1e-6));
  SurfaceHit<double> h;
  REQUIRE(intersect_quadric(g, at_vertex, direction_z(at_vertex), h) == HitStatus::Ok);
  CHECK(h.x == Approx((*forward)[0]).margin(1e-9));
  CHECK(h.z + 0.66 == Approx((*forward)[1]).margin(1e-9));
  CHECK(h.t > ahead);
  at_vertex.t_origin = ahead + 50.0; // the light is already past both roots: none forward
  CHECK(intersect_quadric(g, at_vertex, direction_z(at_vertex), h) == HitStatus::Missed);
  at_vertex.t_origin = -std::numeric_limits<double>::infinity(); // an input ray: the whole line
  REQUIRE(intersect_quadric(g, at_vertex, direction_z(at_vertex), h) == HitStatus::Ok);
  CHECK(h.x == Approx(-8.264101).margin(1e-6)); // then the first root on the vertex hemisphere
}

// A curved stop (R -20, air on both sides, semi-aperture 6) 10 mm behind a weak positive lens. A ray
// whose true hit on the stop lies at 5.9 mm from the axis passes, though it crosses the stop's
// vertex plane at more than 6 mm; a hit at 6.1 mm is vignetted.
TEST_CASE("a curved stop is tested at the ray's hit point", "[trace][aperture]") {
  const LensFile file = frontend::parse_lens_string(R"(lens "curved stop" {
  surface { radius 60 thickness 3 medium index 1.5 semi_aperture 12 }
  surface { radius -200 thickness 10 medium air semi_aperture 12 }
  stop { radius -20 thickness 30 semi_aperture 6 }
  surface { flat thickness 1 medium index 1.5 semi_aperture 20 }
  surface { flat thickness 10 medium air semi_aperture 20 }
})",
                                                    "curved-stop.lens");
  const paths::LightPath light = paths::image_path(file.lens, {});
  // Aim parallel rays with dx = 0.2: find by bisection the input heights whose stop hit is at 5.9
  // and 6.1 mm, then trace those.
  auto stop_hit = [&](double x0, double& plane_x) {
    Ray<double> r{x0, 0.0, 0.2, 0.0, +1};
    double hx = NAN;
    transfer(light.path, r, kLambdaD_nm, 0.0,
             [&](const Event& e, std::size_t, const Ray<double>& ray, const InterfaceHit<double>* hit) {
      if (e.kind == EventKind::Propagate && e.surface == 1) plane_x = ray.x; // arrived at the stop's plane
      if (e.surface != 2) return;
      if (hit) hx = hit->surface.x;
      if (e.kind == EventKind::Record) CHECK(ray.x == hx); // the stop pass is recorded at the hit
    });
    return hx;
  };
  auto height_for = [&](double target) {
    double lo = -12, hi = 12, plane = 0;
    for (int k = 0; k < 100; ++k) {
      const double m = 0.5 * (lo + hi);
      (stop_hit(m, plane) < target ? lo : hi) = m;
    }
    return 0.5 * (lo + hi);
  };
  double plane_x = 0;
  const double inside = height_for(5.9), outside = height_for(6.1);
  CHECK(stop_hit(inside, plane_x) == Approx(5.9).margin(1e-9));
  CHECK(plane_x > 6.0); // at the stop's vertex plane the ray is outside the semi-aperture
  CHECK(to_string(trace(light.path, {inside, 0.0, 0.2, 0.0, +1}, kLambdaD_nm).status) == "ok");
  CHECK(to_string(trace(light.path, {outside, 0.0, 0.2, 0.0, +1}, kLambdaD_nm).status) == "vignetted:3");
}

// Glass 1.5 -> air at the sphere R 18, near its rim: the normal is so steep that the refracted
// direction has dz = -0.32. The ray stops there, `backward:1`, rather than being traced on (it
// used to fail later as tir:K / missed:K or come out vignetted).
TEST_CASE("a refraction that turns the ray back is backward:K; TIR is tir:K", "[trace][status]") {
  const Dispersion glass = constant_index(1.5);
  Path path;
  path.events = {refract(0, 18.0, &glass, nullptr), propagate(0, 2.0), refract(1, -30.0, nullptr, &glass),
                 propagate(1, 10.0)};
  const Ray<double> in{16.5, 0.0, -0.95, 0.0, +1};
  Tracer2d ref{in.x, 0.0, in.dx, std::sqrt(1 - in.dx * in.dx)};
  REQUIRE(ref.refract(0.0, 18.0, 1.5, 1.0));
  CHECK(ref.dz < -0.3); // independently: the refracted ray runs towards -z
  const TraceResult r = trace(path, in, kLambdaD_nm);
  CHECK(r.status.status == RayStatus::Backwards);
  CHECK(to_string(r.status) == "backward:1");
  CHECK(std::isnan(r.ray.x));

  // Beyond the critical angle at the same surface: TIR, reported as such.
  const Ray<double> tir{9.5, 0.0, 0.0, 0.0, +1}; // sin i = 9.5 / 18 = 0.53 < 1/1.5: refracts
  CHECK(to_string(trace(path, tir, kLambdaD_nm).status) != "tir:1");
  const Ray<double> tir2{14.0, 0.0, 0.0, 0.0, +1}; // sin i = 14 / 18 = 0.78 > 1/1.5
  CHECK(to_string(trace(path, tir2, kLambdaD_nm).status) == "tir:1");

  // A ghost legitimately runs backwards after a Reflect: ok, dz < 0 until the second reflection.
  Path ghost;
  Event mirror = refract(1, -30.0, nullptr, nullptr);
  mirror.kind = EventKind::Reflect;
  Event mirror2 = refract(0, 0.0, nullptr, nullptr);
  mirror2.kind = EventKind::Reflect;
  ghost.events = {propagate(0, 2.0), mirror, propagate(0, -2.0), mirror2, propagate(0, 2.0)};
  const TraceResult gr = trace(ghost, {1.0, 0.0, 0.05, 0.0, +1}, kLambdaD_nm);
  CHECK(gr.status.ok());
  CHECK(gr.ray.direction == +1);
  // A reflection near the rim of a hemisphere, where the normal is almost perpendicular to the
  // axis, does not turn a ray parallel to the axis (dz = +0.996 after it): against the path.
  Path grazing;
  Event rim = refract(0, 10.0, nullptr, nullptr);
  rim.kind = EventKind::Reflect;
  grazing.events = {rim, propagate(0, -5.0)};
  const TraceResult rr = trace(grazing, {9.99, 0.0, 0.0, 0.0, +1}, kLambdaD_nm);
  CHECK(to_string(rr.status) == "backward:1");
}

// A ray that fails by total internal reflection reports tir:K at the surface where it happens, in
// the exact tracer and in the paths stage's walk (the two ways statuses reach users), and never
// missed:K. Glass 1.8 ending in a sphere of radius -15: a parallel ray at height h meets it at
// sin(i) = h/15, past the critical angle (1/1.8) above h = 8.33 mm.
TEST_CASE("total internal reflection is reported as tir:K", "[trace][tir]") {
  const LensFile file = frontend::parse_lens_string(R"(lens "TIR block" {
  stop {    flat       thickness 5  semi_aperture 12 }
  surface { flat       thickness 20 medium index 1.8 semi_aperture 12 }
  surface { radius -15 thickness 30 medium air semi_aperture 12 }
})",
                                                    "tir.lens");
  const paths::LightPath light = paths::image_path(file.lens, {});
  const double critical = 15.0 / 1.8;
  for (double h : {0.0, 5.0, critical - 1e-6, critical + 1e-6, 9.0, 11.9}) {
    INFO("h = " << h);
    const bool tir = h > critical;
    for (const Ray<double>& in : {Ray<double>{h, 0, 0, 0, +1}, Ray<double>{0, -h, 0, 0, +1}}) {
      const TraceResult r = trace(light.path, in, kLambdaD_nm);
      CHECK(to_string(r.status) == (tir ? "tir:3" : "ok"));
      paths::PathState<double> st;
      st.ray = in;
      const paths::WalkStatus w = paths::walk(light, st, kLambdaD_nm, 0.0);
      CHECK(to_string(w.fatal) == (tir ? "tir:3" : "ok"));
      if (tir) CHECK(describe(w.fatal) == "total internal reflection at surface 3");
    }
  }
}
