// Building the camera polynomial: one Tps ray walked from the sensor to the front element, the
// map (sensor point, sensor-side direction) → (sensor point, stop point) inverted as a series
// and composed into every output; the weight from the inverse's derivatives.
#include "compiler/camera/camera.h"

#include "compiler/camera/stop_walk.h"
#include "compiler/optics/transfer.h"
#include "compiler/paths/walk.h"
#include "compiler/poly/map_inverse.h"
#include "compiler/poly/print.h"
#include "polyc/polyc.h"

#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>

namespace polyc::camera {
namespace {

using poly::Tps;
using poly::TpsSystem;

void check_options(const CameraOptions& o) {
  if (o.degree < 1 || o.degree + 1 > poly::kMaxDegree - 1)
    throw std::invalid_argument("camera degree " + std::to_string(o.degree) + " is out of range (1.." +
                                std::to_string(poly::kMaxDegree - 2) + ")");
  if (!(o.lambda_nm > 0.0) || (o.vary_lambda() && !(o.lambda_min_nm > 0.0)))
    throw std::invalid_argument("the camera's wavelength must be positive (nm)");
}

} // namespace

CameraGeometry camera_geometry(const LensSystem& lens, const CameraOptions& options) {
  check_options(options);
  CameraGeometry g;
  if (lens.stop_index < 0) throw std::invalid_argument("the lens has no aperture stop; the camera samples the stop");
  g.stop_surface = lens.stop_index;
  g.stop_radius = lens.surfaces[std::size_t(g.stop_surface)].semi_aperture;
  if (!(g.stop_radius > 0.0))
    throw std::invalid_argument("the aperture stop (surface " + std::to_string(g.stop_surface + 1) +
                                ") has no semi-aperture; the camera needs the stop radius");
  if (options.zoom < 0 || options.zoom >= lens.zoom_count())
    throw std::invalid_argument("zoom position " + std::to_string(options.zoom) + " is out of range (0.." +
                                std::to_string(lens.zoom_count() - 1) + ")");
  g.zoom = options.zoom;
  paths::PathOptions po;
  po.zoom = options.zoom;
  g.lens = std::make_shared<const LensSystem>(lens);
  g.path = paths::camera_path(*g.lens, po);
  // The sensor shift lengthens the first flight (sensor → last vertex, a negative distance); as
  // an input it rides on the flight's zoom coefficient, the only one the camera path uses.
  optics::Event& first = g.path.path.events.front();
  if (first.kind != optics::EventKind::Propagate)
    throw std::invalid_argument("the camera path starts without a flight");
  g.focus_mm = options.focus_mm;
  first.distance -= options.focus_mm;
  if (options.vary_focus()) {
    first.distance_t1 = -1.0;
    g.focus_half_range = options.focus_range_mm;
  }
  if (!(first.distance < 0.0))
    throw std::invalid_argument("a sensor shift of " + std::to_string(options.focus_mm) +
                                " mm puts the sensor in front of the last surface");
  bool found = false;
  for (std::size_t i = 0; i < g.path.path.events.size(); ++i) {
    const optics::Event& e = g.path.path.events[i];
    if (optics::is_stop_pass(e) && !found) g.stop_event = i, found = true;
    if (options.apertures && e.kind == optics::EventKind::Refract && e.semi_aperture > 0.0 &&
        e.surface != g.stop_surface)
      g.aperture_surfaces.push_back(e.surface);
  }
  if (!found) throw std::invalid_argument("the camera path does not pass the stop");
  g.sensor_half_x = lens.sensor.width / 2;
  g.sensor_half_y = lens.sensor.height / 2;
  if (options.vary_lambda()) {
    g.lambda_nm = 0.5 * (options.lambda_min_nm + options.lambda_max_nm);
    g.lambda_half_band = 0.5 * (options.lambda_max_nm - options.lambda_min_nm);
  } else {
    g.lambda_nm = options.lambda_nm;
  }
  int next_input = 4;
  if (options.vary_lambda()) g.lambda_input = next_input++;
  if (options.vary_focus()) g.focus_input = next_input++;

  // The direction scale: the axial sensor point's cone that fills the stop, to first order
  // (stop_x ≈ B dx), so that u, v and the normalized direction are alike in size.
  const double probe = 1e-5;
  optics::Ray<double> ray{0.0, 0.0, probe, 0.0, -1};
  double stop_x = 0.0;
  const optics::TraceStatus s = optics::transfer(
      g.path.path, 0, g.stop_event + 1, ray, g.lambda_nm, 0.0,
      [&](const optics::Event&, std::size_t i, const optics::Ray<double>& r, const optics::InterfaceHit<double>*) {
    if (i == g.stop_event) stop_x = r.x;
      });
  const double b = stop_x / probe;
  if (!s.ok() || !(std::abs(b) > 1e-9))
    throw std::invalid_argument("the axial ray from the sensor does not reach the stop (" + optics::describe(s) + ")");
  g.direction_scale = std::min(0.9, g.stop_radius / std::abs(b));
  g.front = options.front == FrontReference::Surface ? FrontReference::Surface : FrontReference::Vertex;
  return g;
}

CameraPolynomial build_camera(const LensSystem& lens, const CameraOptions& options) {
  CameraPolynomial cam;
  cam.geometry = camera_geometry(lens, options);
  CameraGeometry& geometry = cam.geometry;
  const bool automatic = options.front == FrontReference::Auto || options.domain == CameraDomain::Auto;
  std::optional<ImageCircle> circle;
  if (automatic || options.domain == CameraDomain::ImageCircle) circle = image_circle(geometry);
  const bool wide = circle && circle->inside_frame; // the frame's corners have no ray: a fisheye
  if (options.front == FrontReference::Surface || (options.front == FrontReference::Auto && wide))
    geometry.front = FrontReference::Surface;
  std::size_t next_output = kOutFirstAperture + geometry.aperture_surfaces.size();
  if (geometry.surface_front()) geometry.z_output = int(next_output++);
  if (options.domain == CameraDomain::ImageCircle || (options.domain == CameraDomain::Auto && wide)) {
    if (options.degree < 2) throw std::invalid_argument("a camera with an image circle needs degree 2 or more");
    if (circle->inside_frame) {
      geometry.circle_radius = circle->radius_mm;
      geometry.circle_slope = circle->slope;
      geometry.circle_output = int(next_output++);
    }
  }
  const CameraGeometry& g = cam.geometry;
  const int N = options.degree, D = N + 1;
  const bool lambda_var = options.vary_lambda();
  const int V = 4 + (lambda_var ? 1 : 0) + (options.vary_focus() ? 1 : 0);
  const auto table = poly::MonomialTable::get(V, D);
  auto var = [&](int v) { return Tps::variable(table, v); };

  optics::Ray<Tps> ray;
  ray.x = g.sensor_half_x * var(0);
  ray.y = g.sensor_half_y * var(1);
  ray.dx = g.direction_scale * var(2);
  ray.dy = g.direction_scale * var(3);
  ray.direction = -1;
  const Tps lambda = lambda_var ? g.lambda_nm + g.lambda_half_band * var(g.lambda_input)
                                : Tps(g.lambda_nm) + Tps(table);
  const Tps zoom = g.focus_input >= 0 ? g.focus_half_range * var(g.focus_input) : Tps(table);
  StopWalk<CameraGeometry, Tps> walk{g, lambda, 0.0, 0.0, 1.0, {}};
  Tps hit_x, hit_y, hit_z; // the hit on the first surface (FrontReference::Surface)
  auto observer =
      [&](const optics::Event& e, std::size_t i, const optics::Ray<Tps>& r, const optics::InterfaceHit<Tps>* hit) {
    walk(e, i, r, hit);
    if (hit && e.surface == 0) hit_x = hit->surface.x, hit_y = hit->surface.y, hit_z = hit->surface.z;
  };
  const optics::TraceStatus s = optics::transfer(g.path.path, ray, lambda, zoom, observer);
  if (!s.ok())
    throw std::invalid_argument("the camera path cannot be expanded about the axis: the axial ray " +
                                optics::describe(s));

  auto lifted = [&](const Tps& t) { return t.has_table() ? t : t + Tps(table); };
  std::vector<Tps> fwd = {var(0), var(1), lifted(walk.stop_x) / g.stop_radius, lifted(walk.stop_y) / g.stop_radius};
  for (int v = 4; v < V; ++v) fwd.push_back(var(v)); // lambda, focus: passed through
  cam.forward = TpsSystem(fwd);
  cam.inverse = poly::inverse(cam.forward);
  const TpsSystem& inv = cam.inverse;

  std::vector<Tps> ends;
  if (g.surface_front()) {
    // Stereographic direction: (dx, dy) / (1 − dz) with dz = −sqrt(1 − dx² − dy²) towards the scene.
    const Tps dx = lifted(ray.dx), dy = lifted(ray.dy);
    const Tps denominator = 1.0 + sqrt(1.0 - dx * dx - dy * dy);
    ends = {lifted(hit_x), lifted(hit_y), dx / denominator, dy / denominator, lifted(walk.transmittance)};
  } else {
    ends = {lifted(ray.x), lifted(ray.y), lifted(ray.dx), lifted(ray.dy), lifted(walk.transmittance)};
  }
  for (const Tps& a : walk.apertures) ends.push_back(lifted(a));
  if (g.surface_front()) ends.push_back(lifted(hit_z));
  const TpsSystem composed = TpsSystem(ends).compose(inv);

  // weight = π T |det ∂(dx_s, dy_s)/∂(u, v)|: the projected solid angle at the sensor per unit
  // of the (u, v) disk, whose area is π; exact to degree N from the degree-(N+1) inverse.
  const Tps det = (inv[2].derivative(2) * inv[3].derivative(3) - inv[2].derivative(3) * inv[3].derivative(2)) *
                  (g.direction_scale * g.direction_scale);
  const double sign = det.constant_term() < 0.0 ? -1.0 : 1.0;
  const Tps weight = std::numbers::pi * sign * det * composed[4];

  std::vector<Tps> outs;
  for (std::size_t k = 0; k < 5; ++k) outs.push_back(composed[k].with_degree(N));
  outs.push_back(weight.with_degree(N));
  const int aperture_degree = options.aperture_degree > 0 ? std::min(N, options.aperture_degree) : N;
  for (std::size_t k = 5; k < 5 + walk.apertures.size(); ++k) outs.push_back(composed[k].with_degree(aperture_degree));
  for (std::size_t k = 5 + walk.apertures.size(); k < composed.size(); ++k) outs.push_back(composed[k].with_degree(N));
  if (g.circle_radius > 0.0) {
    // (x² + y² − slope (x u + y v)) / R² in the normalized inputs (x = half_x x̃): exact, degree 2.
    const Tps x = g.sensor_half_x * var(0), y = g.sensor_half_y * var(1);
    outs.push_back(
        ((x * x + y * y - g.circle_slope * (x * var(2) + y * var(3))) * (1.0 / (g.circle_radius * g.circle_radius)))
            .with_degree(N));
  }

  std::vector<poly::Variable> inputs = {{POLYC_INPUT_X_SENSOR, 0.0, g.sensor_half_x},
                                        {POLYC_INPUT_Y_SENSOR, 0.0, g.sensor_half_y},
                                        {POLYC_INPUT_U, 0.0, 1.0},
                                        {POLYC_INPUT_V, 0.0, 1.0}};
  if (lambda_var) inputs.push_back({POLYC_INPUT_LAMBDA, g.lambda_nm, g.lambda_half_band});
  if (g.focus_input >= 0) inputs.push_back({POLYC_INPUT_FOCUS, g.focus_mm, g.focus_half_range});
  std::vector<std::string> names = {POLYC_OUTPUT_X,  POLYC_OUTPUT_Y, POLYC_OUTPUT_DX,
                                    POLYC_OUTPUT_DY, POLYC_OUTPUT_T, POLYC_OUTPUT_WEIGHT};
  if (g.surface_front()) names[kOutDx] = POLYC_OUTPUT_SX, names[kOutDy] = POLYC_OUTPUT_SY;
  for (int surface : g.aperture_surfaces) names.push_back(names::aperture_output(surface + 1));
  if (g.surface_front()) names.push_back(POLYC_OUTPUT_Z);
  if (g.circle_radius > 0.0) names.push_back(POLYC_OUTPUT_CIRCLE);
  cam.system = poly::to_poly_system(TpsSystem(outs), POLYC_PATH_CAMERA, inputs, names);
  cam.system.degree = N;
  cam.sensor_direction = poly::to_poly_system(
      TpsSystem({(g.direction_scale * inv[2]).with_degree(N), (g.direction_scale * inv[3]).with_degree(N)}),
      "camera_sensor_direction", inputs, {"dx_sensor", "dy_sensor"});
  cam.sensor_direction.degree = N;
  return cam;
}

FrontReference parse_front(const std::string& t) {
  if (t == "vertex") return FrontReference::Vertex;
  if (t == "surface") return FrontReference::Surface;
  if (t == "auto") return FrontReference::Auto;
  throw std::invalid_argument("front reference '" + t + "': expected vertex, surface or auto");
}

CameraDomain parse_domain(const std::string& t) {
  if (t == "frame") return CameraDomain::Frame;
  if (t == "circle") return CameraDomain::ImageCircle;
  if (t == "auto") return CameraDomain::Auto;
  throw std::invalid_argument("camera domain '" + t + "': expected frame, circle or auto");
}

const char* to_string(FrontReference f) {
  return f == FrontReference::Surface ? "surface" : f == FrontReference::Vertex ? "vertex" : "auto";
}

paths::LightPath image_path_to_sensor(const LensSystem& lens, int zoom, double focus_mm) {
  paths::PathOptions po;
  po.zoom = zoom;
  paths::LightPath image = paths::image_path(lens, po);
  for (auto e = image.path.events.rbegin(); e != image.path.events.rend(); ++e)
    if (e->kind == optics::EventKind::Propagate) {
      e->distance += focus_mm; // the last flight, to the sensor
      break;
    }
  return image;
}

void physical_inputs(const CameraGeometry& g, const CameraSample& s, double* in) {
  in[0] = s.x_sensor, in[1] = s.y_sensor, in[2] = s.u, in[3] = s.v;
  if (g.lambda_input >= 0) in[g.lambda_input] = s.lambda_nm;
  if (g.focus_input >= 0) in[g.focus_input] = s.focus_mm;
}

std::string to_string(const CameraRay& r) {
  switch (r.status) {
  case CameraStatus::Ok: return "ok";
  case CameraStatus::Vignetted: return "vignetted:" + std::to_string(r.blocked.surface + 1);
  case CameraStatus::OutsideAperture: return "outside-aperture";
  case CameraStatus::NoSolution: return r.blocked.ok() ? "no-solution" : "no-solution:" + optics::to_string(r.blocked);
  case CameraStatus::BadInput: return "bad-input";
  case CameraStatus::OutsideCircle: return "outside-image-circle";
  }
  return "unknown";
}

optics::Ray<double> CameraRay::at_vertex_plane() const {
  if (z == 0.0) return ray;
  // Along the line from (x, y, z) to z = 0: s = −z / dz (dz < 0 towards the scene).
  const double dz = -std::sqrt(std::max(0.0, 1.0 - ray.dx * ray.dx - ray.dy * ray.dy));
  const double s = -z / dz;
  return {ray.x + s * ray.dx, ray.y + s * ray.dy, ray.dx, ray.dy, -1};
}

CameraRay ray_from_outputs(const CameraPolynomial& camera, const CameraSample& sample, const double* out) {
  const CameraGeometry& g = camera.geometry;
  CameraRay r;
  r.ray = {out[kOutX], out[kOutY], out[kOutDx], out[kOutDy], -1};
  if (g.surface_front()) {
    double dz;
    from_stereographic(out[kOutDx], out[kOutDy], r.ray.dx, r.ray.dy, dz);
    r.z = out[g.z_output];
  }
  r.transmittance = out[kOutT];
  r.weight = out[kOutWeight];
  const double rho2 = sample.u * sample.u + sample.v * sample.v;
  if (!std::isfinite(rho2) || !std::isfinite(sample.x_sensor) || !std::isfinite(sample.y_sensor)) {
    r.status = CameraStatus::BadInput;
  } else if (rho2 > 1.0) {
    r.status = CameraStatus::OutsideAperture;
  } else if (g.circle_output >= 0 && out[g.circle_output] > 1.0) {
    r.status = CameraStatus::OutsideCircle;
  } else {
    const auto& apertures = camera.geometry.aperture_surfaces;
    for (std::size_t k = 0; k < apertures.size(); ++k)
      if (out[kOutFirstAperture + k] > 1.0) {
        r.status = CameraStatus::Vignetted;
        r.blocked = {optics::RayStatus::Vignetted, apertures[k], -1};
        break;
      }
  }
  if (r.status != CameraStatus::Ok) r.weight = 0.0;
  return r;
}

void evaluate_polynomial(const CameraPolynomial& camera, std::span<const CameraSample> samples,
                         std::span<CameraRay> rays) {
  const poly::PolySystem& sys = camera.system;
  std::vector<double> in(sys.inputs.size()), out(sys.outputs.size());
  for (std::size_t i = 0; i < samples.size() && i < rays.size(); ++i) {
    const CameraSample& s = samples[i];
    physical_inputs(camera.geometry, s, in.data());
    poly::evaluate(sys, in.data(), out.data());
    rays[i] = ray_from_outputs(camera, s, out.data());
  }
}

} // namespace polyc::camera
