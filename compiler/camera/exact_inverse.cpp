// Safeguarded Newton for the exact camera ray: bounded steps, a backtracking line search on the
// stop-position residual that also backs away from rays the tracer cannot follow (missed, TIR),
// and a status when no direction reaches the stop point.
#include "compiler/camera/exact_inverse.h"

#include "compiler/optics/transfer.h"
#include "compiler/paths/walk.h"
#include "compiler/poly/tps.h"

#include <cmath>
#include <numbers>

namespace polyc::camera {

StopMap stop_map(const CameraGeometry& g, double x_sensor, double y_sensor, double dx, double dy, double lambda_nm,
                 double focus_offset) {
  static thread_local const auto table = poly::MonomialTable::get(2, 1);
  StopMap m;
  optics::Ray<poly::Tps> ray;
  // Every series carries the table: bare constants meeting in a division lose the derivatives.
  const poly::Tps zero(table);
  ray.x = x_sensor + zero;
  ray.y = y_sensor + zero;
  ray.dx = poly::Tps::variable(table, 0, dx);
  ray.dy = poly::Tps::variable(table, 1, dy);
  ray.direction = -1;
  const poly::Tps lambda = lambda_nm + zero, zoom = focus_offset + zero;
  poly::Tps sx, sy;
  try {
    m.status = optics::transfer(g.path.path, 0, g.stop_event + 1, ray, lambda, zoom,
                                [&](const optics::Event&, std::size_t i, const optics::Ray<poly::Tps>& r,
                                    const optics::InterfaceHit<poly::Tps>*) {
      if (i == g.stop_event) sx = r.x, sy = r.y;
    });
  } catch (const poly::TpsError&) {
    // A degenerate series operation (a division by an exactly vanishing first-order series) is
    // a ray this tracer cannot follow: Newton's line search backs away from it.
    m.status = {optics::RayStatus::BadInput, -1, -1};
    return m;
  }
  if (!m.status.ok()) return m;
  if (!sx.has_table()) sx = sx + poly::Tps(table);
  if (!sy.has_table()) sy = sy + poly::Tps(table);
  m.x = sx.constant_term();
  m.y = sy.constant_term();
  m.jacobian[0][0] = sx.coefficient(1);
  m.jacobian[0][1] = sx.coefficient(2);
  m.jacobian[1][0] = sy.coefficient(1);
  m.jacobian[1][1] = sy.coefficient(2);
  if (!std::isfinite(m.x) || !std::isfinite(m.y)) m.status = {optics::RayStatus::BadInput, -1, -1};
  return m;
}

namespace {

// The stop position alone, by the double tracer (the line search's residuals): a tenth of the
// cost of the first-order series.
optics::TraceStatus stop_position(const CameraGeometry& g, double xs, double ys, double dx, double dy, double lambda_nm,
                                  double focus, double& x, double& y) {
  optics::Ray<double> ray{xs, ys, dx, dy, -1};
  const optics::TraceStatus st = optics::transfer(
      g.path.path, 0, g.stop_event + 1, ray, lambda_nm, focus,
      [&](const optics::Event&, std::size_t i, const optics::Ray<double>& r, const optics::InterfaceHit<double>*) {
    if (i == g.stop_event) x = r.x, y = r.y;
      });
  if (st.ok() && !(std::isfinite(x) && std::isfinite(y))) return {optics::RayStatus::BadInput, -1, -1};
  return st;
}

} // namespace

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
  auto usable = [](double dx, double dy) {
    return std::isfinite(dx) && std::isfinite(dy) && dx * dx + dy * dy < 0.999;
  };
  auto residual = [&](const StopMap& m) { return std::hypot(m.x - tx, m.y - ty); };

  // Start at the given direction; where the tracer cannot follow it, back towards the axis.
  double d[2] = {0.0, 0.0};
  if (start && usable(start[0], start[1])) d[0] = start[0], d[1] = start[1];
  StopMap m = stop_map(g, s.x_sensor, s.y_sensor, d[0], d[1], s.lambda_nm, focus);
  for (int k = 0; k < 30 && !m.status.ok(); ++k) {
    d[0] *= 0.5, d[1] *= 0.5;
    m = stop_map(g, s.x_sensor, s.y_sensor, d[0], d[1], s.lambda_nm, focus);
  }
  if (!m.status.ok()) {
    out.status = CameraStatus::NoSolution;
    out.blocked = m.status;
    return out;
  }
  // A step moves the direction by at most this much (direction units): Newton's full step
  // near the solution, a bounded one far from it.
  const double max_step = 0.25;
  double r = residual(m);
  optics::TraceStatus last_failure;
  bool converged = r <= o.tolerance_mm;
  int it = 0;
  for (; it < o.max_iterations && !converged; ++it) {
    const double(&J)[2][2] = m.jacobian;
    const double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
    if (!(std::abs(det) > 0.0) || !std::isfinite(det)) break;
    const double ex = m.x - tx, ey = m.y - ty;
    double step[2] = {-(J[1][1] * ex - J[0][1] * ey) / det, -(-J[1][0] * ex + J[0][0] * ey) / det};
    const double len = std::hypot(step[0], step[1]);
    if (len > max_step) step[0] *= max_step / len, step[1] *= max_step / len;
    double alpha = 1.0;
    bool accepted = false;
    for (int h = 0; h <= o.max_halvings; ++h, alpha *= 0.5) {
      const double c[2] = {d[0] + alpha * step[0], d[1] + alpha * step[1]};
      if (!usable(c[0], c[1])) continue;
      double cx = NAN, cy = NAN;
      const optics::TraceStatus cs = stop_position(g, s.x_sensor, s.y_sensor, c[0], c[1], s.lambda_nm, focus, cx, cy);
      if (!cs.ok()) {
        last_failure = cs;
        continue;
      }
      const double rc = std::hypot(cx - tx, cy - ty);
      if (rc < (1.0 - 1e-4 * alpha) * r || rc <= o.tolerance_mm) {
        // Accepted: the exact derivative at the new point (the next step, and the weight).
        const StopMap mc = stop_map(g, s.x_sensor, s.y_sensor, c[0], c[1], s.lambda_nm, focus);
        if (!mc.status.ok()) {
          last_failure = mc.status;
          continue;
        }
        d[0] = c[0], d[1] = c[1];
        m = mc;
        r = residual(mc);
        accepted = true;
        break;
      }
    }
    if (!accepted) break;
    converged = r <= o.tolerance_mm;
  }
  out.iterations = it;
  out.residual_mm = r;
  if (!converged) {
    out.status = CameraStatus::NoSolution;
    out.blocked = last_failure;
    return out;
  }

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
