// The light polynomial: one Tps ray from the scene plane through the image path, the map to the
// stop inverted as a series (poly::inverse, as build_camera does on the sensor side) and composed;
// the weight from the inverse's derivatives. The exact reference by stop_newton.
#include "compiler/camera/light_trace.h"

#include "compiler/camera/stop_walk.h"
#include "compiler/optics/transfer.h"
#include "compiler/paths/walk.h"
#include "compiler/poly/map_inverse.h"
#include "compiler/poly/print.h"
#include "polyc/polyc.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace polyc::camera {
namespace {

using poly::Tps;
using poly::TpsSystem;

// Stop and sensor x of one exact ray from the scene plane (the linear probes of the geometry).
bool probe(const LightTraceGeometry& g, double x, double dx, double& stop_x, double& sensor_x) {
  optics::Ray<double> ray{x, 0.0, dx, 0.0, +1};
  const optics::TraceStatus s = optics::transfer(
      g.path.path, ray, g.lambda_nm, 0.0,
      [&](const optics::Event&, std::size_t i, const optics::Ray<double>& r, const optics::InterfaceHit<double>*) {
    if (i == g.stop_event) stop_x = r.x;
      });
  sensor_x = ray.x;
  return s.ok();
}

} // namespace

LightTraceGeometry light_trace_geometry(const LensSystem& lens, const LightTraceOptions& o) {
  if (o.degree < 1 || o.degree + 1 > poly::kMaxDegree - 1)
    throw std::invalid_argument("light-trace degree " + std::to_string(o.degree) + " is out of range (1.." +
                                std::to_string(poly::kMaxDegree - 2) + ")");
  if (!(o.lambda_nm > 0.0) || (o.vary_lambda() && !(o.lambda_min_nm > 0.0)))
    throw std::invalid_argument("the wavelength must be positive (nm)");
  if (!(o.object_distance_mm > 0.0) || !std::isfinite(o.object_distance_mm))
    throw std::invalid_argument("the scene plane's distance must be a positive number of mm (in front of the lens)");
  if (!(o.field_half_mm >= 0.0)) throw std::invalid_argument("the scene field's half size must not be negative");
  LightTraceGeometry g;
  if (lens.stop_index < 0) throw std::invalid_argument("the lens has no aperture stop; light tracing samples the stop");
  g.stop_surface = lens.stop_index;
  g.stop_radius = lens.surfaces[std::size_t(g.stop_surface)].semi_aperture;
  if (!(g.stop_radius > 0.0))
    throw std::invalid_argument("the aperture stop (surface " + std::to_string(g.stop_surface + 1) +
                                ") has no semi-aperture; light tracing needs the stop radius");
  if (o.zoom < 0 || o.zoom >= lens.zoom_count())
    throw std::invalid_argument("zoom position " + std::to_string(o.zoom) + " is out of range (0.." +
                                std::to_string(lens.zoom_count() - 1) + ")");
  g.lens = std::make_shared<const LensSystem>(lens);
  paths::PathOptions po;
  po.zoom = o.zoom;
  po.entrance_z = -o.object_distance_mm;
  g.path = paths::image_path(*g.lens, po);
  for (auto e = g.path.path.events.rbegin(); e != g.path.path.events.rend(); ++e)
    if (e->kind == optics::EventKind::Propagate) {
      e->distance += o.focus_mm; // the last flight, to the sensor
      break;
    }
  g.focus_mm = o.focus_mm;
  g.object_distance_mm = o.object_distance_mm;
  bool found = false;
  for (std::size_t i = 0; i < g.path.path.events.size(); ++i) {
    const optics::Event& e = g.path.path.events[i];
    if (optics::is_stop_pass(e) && !found) g.stop_event = i, found = true;
    if (o.apertures && e.kind == optics::EventKind::Refract && e.semi_aperture > 0.0 && e.surface != g.stop_surface)
      g.aperture_surfaces.push_back(e.surface);
  }
  if (!found) throw std::invalid_argument("the image path does not pass the stop");
  if (o.vary_lambda()) {
    g.lambda_nm = 0.5 * (o.lambda_min_nm + o.lambda_max_nm);
    g.lambda_half_band = 0.5 * (o.lambda_max_nm - o.lambda_min_nm);
    g.lambda_input = 4;
  } else {
    g.lambda_nm = o.lambda_nm;
  }
  // First order: stop_x = A x + B dx, sensor_x = C x + E dx; the chief ray (stop centre) has
  // dx = −A x / B, so the magnification is C − E A / B.
  const double h = 1e-5;
  double a = 0, b = 0, c = 0, e = 0;
  if (!probe(g, h, 0.0, a, c) || !probe(g, 0.0, h, b, e) || !(std::abs(b) > 1e-12))
    throw std::invalid_argument("the axial ray from the scene plane does not reach the stop");
  a /= h, b /= h, c /= h, e /= h;
  g.direction_scale = std::min(0.9, g.stop_radius / std::abs(b));
  const double m = c - e * a / b;
  if (o.field_half_mm > 0.0) g.field_half_mm = o.field_half_mm;
  else if (std::abs(m) > 1e-12) g.field_half_mm = std::hypot(lens.sensor.width, lens.sensor.height) / 2 / std::abs(m);
  else throw std::invalid_argument("the lens does not image the scene plane (magnification 0): give the field size");
  return g;
}

LightTracePolynomial build_light_trace(const LensSystem& lens, const LightTraceOptions& options) {
  LightTracePolynomial lt;
  lt.geometry = light_trace_geometry(lens, options);
  const LightTraceGeometry& g = lt.geometry;
  const int N = options.degree, D = N + 1;
  const int V = 4 + (g.lambda_input >= 0 ? 1 : 0);
  const auto table = poly::MonomialTable::get(V, D);
  auto var = [&](int v) { return Tps::variable(table, v); };

  optics::Ray<Tps> ray;
  ray.x = g.field_half_mm * var(0);
  ray.y = g.field_half_mm * var(1);
  ray.dx = g.direction_scale * var(2);
  ray.dy = g.direction_scale * var(3);
  ray.direction = +1;
  const Tps lambda = g.lambda_input >= 0 ? g.lambda_nm + g.lambda_half_band * var(g.lambda_input)
                                         : Tps(g.lambda_nm) + Tps(table);
  StopWalk<LightTraceGeometry, Tps> walk{g, lambda, 0.0, 0.0, 1.0, {}};
  const optics::TraceStatus s = optics::transfer(g.path.path, ray, lambda, Tps(table), walk);
  if (!s.ok())
    throw std::invalid_argument(
        "the image path cannot be expanded about the axis from the scene plane: the axial ray " + optics::describe(s));

  auto lifted = [&](const Tps& t) { return t.has_table() ? t : t + Tps(table); };
  std::vector<Tps> fwd = {var(0), var(1), lifted(walk.stop_x) / g.stop_radius, lifted(walk.stop_y) / g.stop_radius};
  if (g.lambda_input >= 0) fwd.push_back(var(g.lambda_input));
  lt.forward = TpsSystem(fwd);
  try {
    lt.inverse = poly::inverse(lt.forward);
  } catch (const poly::TpsError& e) {
    throw std::invalid_argument(std::string("the map from the scene direction to the stop is not invertible: ") +
                                e.what());
  }
  const TpsSystem& inv = lt.inverse;

  std::vector<Tps> ends = {lifted(ray.x), lifted(ray.y), lifted(walk.transmittance)};
  for (const Tps& ap : walk.apertures) ends.push_back(lifted(ap));
  const TpsSystem composed = TpsSystem(ends).compose(inv);

  // The direction at the scene point, and the solid angle it sweeps per unit of (u, v):
  // dω = d(dx) d(dy) / dz, so weight = π T |det ∂(dx, dy)/∂(u, v)| / dz (π: the disk's area).
  const Tps dxo = g.direction_scale * inv[2], dyo = g.direction_scale * inv[3];
  const Tps det = (inv[2].derivative(2) * inv[3].derivative(3) - inv[2].derivative(3) * inv[3].derivative(2)) *
                  (g.direction_scale * g.direction_scale);
  const double sign = det.constant_term() < 0.0 ? -1.0 : 1.0;
  const Tps dz = poly::sqrt(1.0 - dxo * dxo - dyo * dyo);
  const Tps weight = std::numbers::pi * sign * det * composed[2] / dz;

  std::vector<Tps> outs = {composed[0].with_degree(N), composed[1].with_degree(N), dxo.with_degree(N),
                           dyo.with_degree(N),         composed[2].with_degree(N), weight.with_degree(N)};
  for (std::size_t k = 3; k < composed.size(); ++k) outs.push_back(composed[k].with_degree(N));

  std::vector<poly::Variable> inputs = {{kInputXObject, 0.0, g.field_half_mm},
                                        {kInputYObject, 0.0, g.field_half_mm},
                                        {POLYC_INPUT_U, 0.0, 1.0},
                                        {POLYC_INPUT_V, 0.0, 1.0}};
  if (g.lambda_input >= 0) inputs.push_back({POLYC_INPUT_LAMBDA, g.lambda_nm, g.lambda_half_band});
  std::vector<std::string> names = {POLYC_OUTPUT_X,  POLYC_OUTPUT_Y, kOutputDxObject,
                                    kOutputDyObject, POLYC_OUTPUT_T, POLYC_OUTPUT_WEIGHT};
  for (int surface : g.aperture_surfaces) names.push_back(names::aperture_output(surface + 1));
  lt.system = poly::to_poly_system(TpsSystem(outs), kLightTracePath, inputs, names);
  lt.system.degree = N;
  return lt;
}

void physical_inputs(const LightTraceGeometry& g, const LightSample& s, double* in) {
  in[0] = s.x_object, in[1] = s.y_object, in[2] = s.u, in[3] = s.v;
  if (g.lambda_input >= 0) in[g.lambda_input] = s.lambda_nm;
}

std::string to_string(const LightRay& r) {
  CameraRay c;
  c.status = r.status;
  c.blocked = r.blocked;
  return to_string(c);
}

namespace {
CameraStatus sample_status(const LightSample& s) {
  const double rho2 = s.u * s.u + s.v * s.v;
  if (!std::isfinite(rho2) || !std::isfinite(s.x_object) || !std::isfinite(s.y_object) || !(s.lambda_nm > 0.0))
    return CameraStatus::BadInput;
  return rho2 > 1.0 ? CameraStatus::OutsideAperture : CameraStatus::Ok;
}
} // namespace

LightRay light_ray_from_outputs(const LightTracePolynomial& light, const LightSample& sample, const double* out) {
  LightRay r;
  r.x_sensor = out[kLightX], r.y_sensor = out[kLightY];
  r.dx = out[kLightDx], r.dy = out[kLightDy];
  r.transmittance = out[kLightT];
  r.weight = out[kLightWeight];
  r.status = sample_status(sample);
  if (r.status == CameraStatus::Ok) {
    const auto& apertures = light.geometry.aperture_surfaces;
    for (std::size_t k = 0; k < apertures.size(); ++k)
      if (out[kLightFirstAperture + k] > 1.0) {
        r.status = CameraStatus::Vignetted;
        r.blocked = {optics::RayStatus::Vignetted, apertures[k], -1};
        break;
      }
  }
  if (r.status == CameraStatus::OutsideAperture || r.status == CameraStatus::BadInput)
    r.x_sensor = r.y_sensor = r.dx = r.dy = NAN; // no ray: the polynomial's values mean nothing there
  if (r.status != CameraStatus::Ok) r.weight = 0.0;
  return r;
}

void evaluate_light_polynomial(const LightTracePolynomial& light, std::span<const LightSample> samples,
                               std::span<LightRay> rays) {
  std::vector<double> in(light.system.inputs.size()), out(light.system.outputs.size());
  for (std::size_t i = 0; i < samples.size() && i < rays.size(); ++i) {
    physical_inputs(light.geometry, samples[i], in.data());
    poly::evaluate(light.system, in.data(), out.data());
    rays[i] = light_ray_from_outputs(light, samples[i], out.data());
  }
}

LightRay exact_light_trace(const LightTraceGeometry& g, const LightSample& s, const double start[2],
                           const ExactInverseOptions& o) {
  LightRay out;
  out.status = sample_status(s);
  if (out.status != CameraStatus::Ok) return out;
  const StopSolve solve = solve_stop_direction(g.path.path, g.stop_event, s.x_object, s.y_object, +1,
                                               s.u * g.stop_radius, s.v * g.stop_radius, s.lambda_nm, 0.0, start, o);
  out.iterations = solve.iterations;
  out.residual_mm = solve.residual_mm;
  if (!solve.converged) {
    out.status = CameraStatus::NoSolution;
    out.blocked = solve.failure;
    return out;
  }
  paths::PathState<double> st;
  st.ray = {s.x_object, s.y_object, solve.direction[0], solve.direction[1], +1};
  const paths::WalkStatus w = paths::walk(g.path, st, s.lambda_nm, 0.0);
  if (!w.ok()) {
    out.status = CameraStatus::NoSolution;
    out.blocked = w.fatal;
    return out;
  }
  out.x_sensor = st.ray.x, out.y_sensor = st.ray.y;
  out.dx = solve.direction[0], out.dy = solve.direction[1];
  out.transmittance = st.transmittance;
  const double(&J)[2][2] = solve.map.jacobian;
  const double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
  const double dz = std::sqrt(1.0 - out.dx * out.dx - out.dy * out.dy);
  out.weight = std::numbers::pi * st.transmittance * g.stop_radius * g.stop_radius / (std::abs(det) * dz);
  if (!w.vignetted.ok() && w.vignetted.surface != g.stop_surface) {
    out.status = CameraStatus::Vignetted;
    out.blocked = w.vignetted;
    out.weight = 0.0;
  }
  return out;
}

void evaluate_light_exact(const LightTracePolynomial& light, std::span<const LightSample> samples,
                          std::span<LightRay> rays, const ExactInverseOptions& options) {
  std::vector<double> in(light.system.inputs.size()), out(light.system.outputs.size());
  for (std::size_t i = 0; i < samples.size() && i < rays.size(); ++i) {
    LightSample s = samples[i];
    if (light.geometry.lambda_input < 0) s.lambda_nm = light.geometry.lambda_nm;
    physical_inputs(light.geometry, s, in.data());
    poly::evaluate(light.system, in.data(), out.data());
    const double start[2] = {out[kLightDx], out[kLightDy]};
    rays[i] = exact_light_trace(light.geometry, s, start, options);
  }
}

} // namespace polyc::camera
