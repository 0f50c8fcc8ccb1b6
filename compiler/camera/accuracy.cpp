// The camera's accuracy as every compiled path carries it: the sensor landing error of the
// polynomial's ray against the exact inverse's samples.
#include "compiler/camera/camera.h"
#include "compiler/camera/exact_inverse.h"
#include "compiler/optics/trace.h"

#include <cmath>
#include <random>

namespace polyc::camera {

LandingError landing_error(const paths::LightPath& image, const CameraGeometry& g, const CameraSample& s,
                           const CameraRay& ray) {
  const optics::TraceResult t = optics::trace(image.path, ray.incoming(), g.lambda_nm);
  double sx = NAN, sy = NAN;
  for (const auto& rec : t.records)
    if (rec.label == optics::stop_label(1)) sx = rec.ray.x, sy = rec.ray.y;
  LandingError e{std::hypot(t.ray.x - s.x_sensor, t.ray.y - s.y_sensor),
                 std::hypot(sx - s.u * g.stop_radius, sy - s.v * g.stop_radius) / g.stop_radius};
  if (!std::isfinite(e.sensor_mm)) e.sensor_mm = 1e3; // the ray misses a surface: 1 m
  if (!std::isfinite(e.stop_fraction)) e.stop_fraction = 1.0;
  return e;
}

double measure_accuracy(CameraPolynomial& camera, const LensSystem& lens, int count, unsigned seed) {
  const CameraGeometry& g = camera.geometry;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<CameraSample> s;
  while (int(s.size()) < count) {
    const double u = unit(rng), v = unit(rng);
    if (u * u + v * v > 1.0) continue;
    const double x = g.sensor_half_x * unit(rng), y = g.sensor_half_y * unit(rng);
    if (circle_value(g, x, y, u, v) <= 1.0) s.push_back({x, y, u, v, g.lambda_nm, g.focus_mm}); // the domain
  }
  std::vector<CameraRay> exact(s.size()), poly(s.size());
  evaluate_exact(camera, s, exact);
  evaluate_polynomial(camera, s, poly);
  const paths::LightPath image = image_path_to_sensor(lens, g.zoom, g.focus_mm);
  double worst = 0, sum = 0, worst_stop = 0;
  std::uint64_t n = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (exact[i].status != CameraStatus::Ok) continue;
    const LandingError e = landing_error(image, g, s[i], poly[i]);
    const double land = e.sensor_mm, stop = e.stop_fraction;
    worst = std::max(worst, land);
    worst_stop = std::max(worst_stop, stop);
    sum += land * land;
    ++n;
  }
  camera.system.accuracy.rays = n;
  camera.system.accuracy.max_error = n ? worst : -1.0;
  camera.system.accuracy.rms_error = n ? std::sqrt(sum / double(n)) : -1.0;
  return worst_stop;
}

RayClassification classify_rays(const CameraPolynomial& camera, int count, unsigned seed) {
  const CameraGeometry& g = camera.geometry;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<CameraSample> s;
  while (int(s.size()) < count) {
    const double u = unit(rng), v = unit(rng);
    if (u * u + v * v <= 1.0)
      s.push_back({g.sensor_half_x * unit(rng), g.sensor_half_y * unit(rng), u, v, g.lambda_nm, g.focus_mm});
  }
  std::vector<CameraRay> exact(s.size()), poly(s.size());
  evaluate_exact(camera, s, exact);
  evaluate_polynomial(camera, s, poly);
  RayClassification c;
  c.samples = s.size();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const bool has = exact[i].status == CameraStatus::Ok, says = poly[i].status == CameraStatus::Ok;
    c.exact_rays += has;
    c.false_rays += says && !has;
    c.missed_rays += has && !says;
  }
  return c;
}

} // namespace polyc::camera
