// Newton with a bounded step and a backtracking line search; the derivative from a degree-1 Tps.
#include "compiler/camera/stop_newton.h"

#include "compiler/optics/transfer.h"
#include "compiler/poly/tps.h"

#include <cmath>

namespace polyc::camera {

StopMap stop_map_on(const optics::Path& path, std::size_t stop_event, double x, double y, int sign, double dx,
                    double dy, double lambda_nm, double zoom) {
  static thread_local const auto table = poly::MonomialTable::get(2, 1);
  StopMap m;
  const poly::Tps zero(table); // every series carries the table (bare constants lose derivatives)
  optics::Ray<poly::Tps> ray;
  ray.x = x + zero;
  ray.y = y + zero;
  ray.dx = poly::Tps::variable(table, 0, dx);
  ray.dy = poly::Tps::variable(table, 1, dy);
  ray.direction = sign;
  const poly::Tps lambda = lambda_nm + zero, z = zoom + zero;
  poly::Tps sx, sy;
  try {
    m.status = optics::transfer(path, 0, stop_event + 1, ray, lambda, z,
                                [&](const optics::Event&, std::size_t i, const optics::Ray<poly::Tps>& r,
                                    const optics::InterfaceHit<poly::Tps>*) {
      if (i == stop_event) sx = r.x, sy = r.y;
    });
  } catch (const poly::TpsError&) {
    m.status = {optics::RayStatus::BadInput, -1, -1};
    return m;
  }
  if (!m.status.ok()) return m;
  if (!sx.has_table()) sx = sx + zero;
  if (!sy.has_table()) sy = sy + zero;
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

// The stop position by the double tracer: the line search's residuals, cheaper than the series.
optics::TraceStatus stop_position(const optics::Path& path, std::size_t stop_event, double x0, double y0, int sign,
                                  double dx, double dy, double lambda_nm, double zoom, double& x, double& y) {
  optics::Ray<double> ray{x0, y0, dx, dy, sign};
  const optics::TraceStatus st = optics::transfer(
      path, 0, stop_event + 1, ray, lambda_nm, zoom,
      [&](const optics::Event&, std::size_t i, const optics::Ray<double>& r, const optics::InterfaceHit<double>*) {
    if (i == stop_event) x = r.x, y = r.y;
      });
  if (st.ok() && !(std::isfinite(x) && std::isfinite(y))) return {optics::RayStatus::BadInput, -1, -1};
  return st;
}

} // namespace

StopSolve solve_stop_direction(const optics::Path& path, std::size_t stop_event, double x, double y, int sign,
                               double tx, double ty, double lambda_nm, double zoom, const double start[2],
                               const ExactInverseOptions& o) {
  StopSolve out;
  auto usable = [](double dx, double dy) {
    return std::isfinite(dx) && std::isfinite(dy) && dx * dx + dy * dy < 0.999;
  };
  double* d = out.direction;
  if (start && usable(start[0], start[1])) d[0] = start[0], d[1] = start[1];
  StopMap m = stop_map_on(path, stop_event, x, y, sign, d[0], d[1], lambda_nm, zoom);
  for (int k = 0; k < 30 && !m.status.ok(); ++k) { // back towards the axis until the tracer follows
    d[0] *= 0.5, d[1] *= 0.5;
    m = stop_map_on(path, stop_event, x, y, sign, d[0], d[1], lambda_nm, zoom);
  }
  if (!m.status.ok()) {
    out.failure = m.status;
    out.map = m;
    return out;
  }
  const double max_step = 0.25; // direction units: Newton's full step near the solution only
  double r = std::hypot(m.x - tx, m.y - ty);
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
      const optics::TraceStatus cs = stop_position(path, stop_event, x, y, sign, c[0], c[1], lambda_nm, zoom, cx, cy);
      if (!cs.ok()) {
        out.failure = cs;
        continue;
      }
      const double rc = std::hypot(cx - tx, cy - ty);
      if (rc < (1.0 - 1e-4 * alpha) * r || rc <= o.tolerance_mm) {
        const StopMap mc = stop_map_on(path, stop_event, x, y, sign, c[0], c[1], lambda_nm, zoom);
        if (!mc.status.ok()) {
          out.failure = mc.status;
          continue;
        }
        d[0] = c[0], d[1] = c[1];
        m = mc;
        r = std::hypot(mc.x - tx, mc.y - ty);
        accepted = true;
        break;
      }
    }
    if (!accepted) break;
    converged = r <= o.tolerance_mm;
  }
  out.converged = converged;
  out.iterations = it;
  out.residual_mm = r;
  out.map = m;
  return out;
}

} // namespace polyc::camera
