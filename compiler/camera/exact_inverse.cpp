// The exact camera ray: the safeguarded Newton solve of stop_newton.h on the camera path (from
// the sensor), then the whole path traced exactly for the ray, T, vignetting and the weight; a
// status when no direction reaches the stop point.
#include "compiler/camera/exact_inverse.h"

#include "compiler/camera/stop_newton.h"
#include "compiler/optics/ray.h"
#include "compiler/paths/walk.h"

#include <cmath>
#include <numbers>

namespace polyc::camera {

StopMap stop_map(const CameraGeometry& g, double x_sensor, double y_sensor, double dx, double dy, double lambda_nm,
                 double focus_offset) {
  // The camera path runs from the sensor (direction -1); the focus offset rides on its zoom input.
  return stop_map_on(g.path.path, g.stop_event, x_sensor, y_sensor, -1, dx, dy, lambda_nm, focus_offset);
}

CameraRay exact_inverse(const CameraGeometry& g, const CameraSample& s, const double start[2],
                        const ExactInverseOptions& o) {
  CameraRay out;
  out.ray = {NAN, NAN, NAN, NAN, -1};
  const double rho2 = s.u * s.u + s.v * s.v;
  if (!std::isfinite(rho2) || !std::isfinite(s.x_sensor) || !std::isfinite(s.y_sensor) || !(s.lambda_nm > 0)) {
    out.status = CameraStatus::BadInput;
    return out;
  }
  if (rho2 > 1.0) {
    out.status = CameraStatus::OutsideAperture;
    return out;
  }
  const double tx = s.u * g.stop_radius, ty = s.v * g.stop_radius;
  const double focus = focus_offset(g, s);
  const StopSolve solve = solve_stop_direction(g.path.path, g.stop_event, s.x_sensor, s.y_sensor, -1, tx, ty,
                                               s.lambda_nm, focus, start, o);
  out.iterations = solve.iterations;
  out.residual_mm = solve.residual_mm;
  if (!solve.converged) {
    out.status = CameraStatus::NoSolution;
    out.blocked = solve.failure;
    return out;
  }
  const double* d = solve.direction;
  const StopMap& m = solve.map;
  out.sensor_direction[0] = d[0], out.sensor_direction[1] = d[1];

  // The whole camera path exactly: the ray at the front, T, the first vignetting.
  paths::PathState<double> st;
  st.ray = {s.x_sensor, s.y_sensor, d[0], d[1], -1};
  const paths::WalkStatus w = paths::walk(g.path, st, s.lambda_nm, focus);
  if (!w.ok()) {
    out.status = CameraStatus::NoSolution;
    out.blocked = w.fatal;
    return out;
  }
  out.ray = st.ray;
  if (g.surface_front()) {
    // The walk leaves the ray at the first vertex plane with the light at its hit, t_origin
    // along it (optics::apply_interface): the hit on the first surface.
    const double t = st.ray.t_origin, dz = optics::direction_z(st.ray);
    out.ray.x = st.ray.x + t * st.ray.dx;
    out.ray.y = st.ray.y + t * st.ray.dy;
    out.z = t * dz;
  }
  out.ray.t_origin = -INFINITY;
  out.transmittance = st.transmittance;
  const double det = m.jacobian[0][0] * m.jacobian[1][1] - m.jacobian[0][1] * m.jacobian[1][0];
  out.weight = std::numbers::pi * st.transmittance * g.stop_radius * g.stop_radius / std::abs(det);
  // The stop itself is the aperture sampled by (u, v); any other semi-aperture vignettes.
  if (!w.vignetted.ok() && w.vignetted.surface != g.stop_surface) {
    out.status = CameraStatus::Vignetted;
    out.blocked = w.vignetted;
    out.weight = 0.0;
  }
  return out;
}

namespace {

// Is there a ray from the sensor point at radius r along the frame's diagonal (a rotationally
// symmetric lens: any direction; the diagonal reaches the frame's corner) through the stop point
// at u along the same direction? `vignetted_counts`: a ray cut by a housing still exists.
// Started from `direction` (the continuation's last solution), which it updates when solved.
bool solves(const CameraGeometry& g, double r, double u, double direction[2], bool vignetted_counts) {
  const double c = g.sensor_half_x / g.half_diagonal(), s = g.sensor_half_y / g.half_diagonal();
  const StopSolve solve = solve_stop_direction(g.path.path, g.stop_event, r * c, r * s, -1, u * g.stop_radius * c,
                                               u * g.stop_radius * s, g.lambda_nm, 0.0, direction, {});
  if (!solve.converged) return false;
  const CameraRay ray = exact_inverse(g, {r * c, r * s, u * c, u * s, g.lambda_nm, g.focus_mm}, solve.direction);
  if (ray.status != CameraStatus::Ok && !(vignetted_counts && ray.status == CameraStatus::Vignetted)) return false;
  direction[0] = solve.direction[0], direction[1] = solve.direction[1];
  return true;
}

// The largest sensor radius along the diagonal with a ray through u: continuation outwards in
// steps of 1/64 of the half diagonal, then bisection to 1e-6 of it between the last solved radius
// and the first that is not.
double edge_radius(const CameraGeometry& g, double u, bool vignetted_counts) {
  const double outer = g.half_diagonal();
  double direction[2] = {0.0, 0.0};
  double inside = 0.0;
  if (!solves(g, 0.0, u, direction, vignetted_counts)) return 0.0;
  const int steps = 64;
  for (int k = 1; k <= steps; ++k) {
    const double r = outer * k / steps;
    double d[2] = {direction[0], direction[1]};
    if (!solves(g, r, u, d, vignetted_counts)) {
      double outside = r;
      while (outside - inside > 1e-6 * outer) {
        const double mid = 0.5 * (inside + outside);
        double m[2] = {direction[0], direction[1]};
        if (solves(g, mid, u, m, vignetted_counts)) inside = mid, direction[0] = m[0], direction[1] = m[1];
        else outside = mid;
      }
      return inside;
    }
    inside = r, direction[0] = d[0], direction[1] = d[1];
  }
  return outer;
}

} // namespace

ImageCircle image_circle(const CameraGeometry& g) {
  ImageCircle c;
  // The circle: where rays end (a fisheye's rim), not where a housing starts to cut them (a
  // wide-angle's corners); its slope: how the edge of the unvignetted rays moves with u.
  c.radius_mm = edge_radius(g, 0.0, true);
  c.inside_frame = c.radius_mm < g.half_diagonal() * (1.0 - 1e-9);
  if (c.inside_frame && c.radius_mm > 0.0) {
    // The edge's radius R(u') ≈ R + k u' in the radial aperture coordinate u'; near r ≈ R,
    // r ≤ R + k u'  ⇔  r² − 2k (r u') ≤ R², and r u' = x u + y v.
    const double k = (edge_radius(g, 0.8, false) - edge_radius(g, -0.8, false)) / 1.6;
    c.slope = 2.0 * k;
  }
  return c;
}

void evaluate_exact(const CameraPolynomial& camera, std::span<const CameraSample> samples, std::span<CameraRay> rays,
                    const ExactInverseOptions& options) {
  const poly::PolySystem& sys = camera.sensor_direction;
  std::vector<double> in(sys.inputs.size());
  double start[2];
  for (std::size_t i = 0; i < samples.size() && i < rays.size(); ++i) {
    CameraSample s = samples[i];
    if (camera.geometry.lambda_input < 0) s.lambda_nm = camera.geometry.lambda_nm; // the camera's fixed one
    physical_inputs(camera.geometry, s, in.data());
    poly::evaluate(sys, in.data(), start);
    rays[i] = exact_inverse(camera.geometry, s, start, options);
  }
}

} // namespace polyc::camera
