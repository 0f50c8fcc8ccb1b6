// The beam polynomial (one Tps walk of the image path over the entrance point), its Jacobian
// outputs, the exact reference with central differences, the Jacobian-filtered splat, the waist
// in closed form and the side view.
#include "compiler/camera/caustic.h"

#include "compiler/codegen/derivatives.h"
#include "compiler/optics/transfer.h"
#include "compiler/paths/walk.h"
#include "compiler/poly/print.h"
#include "polyc/polyc.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace polyc::camera {
namespace {

using poly::Tps;

// The Fresnel product and (x² + y²)/r² at every clear semi-aperture the beam meets (the stop
// included: for a beam it is one more aperture).
struct BeamWalk {
  const paths::LightPath& path;
  const Tps& lambda_nm;
  Tps transmittance;
  std::vector<Tps> apertures;
  void operator()(const optics::Event& e, std::size_t i, const optics::Ray<Tps>& ray,
                  const optics::InterfaceHit<Tps>* hit) {
    if (e.semi_aperture > 0.0 && (hit || e.kind == optics::EventKind::Record)) {
      const Tps& x = hit ? hit->surface.x : ray.x;
      const Tps& y = hit ? hit->surface.y : ray.y;
      apertures.push_back((x * x + y * y) / (e.semi_aperture * e.semi_aperture));
    }
    if (hit) transmittance = transmittance * paths::fresnel_factor(e, path.beyond[i], *hit, lambda_nm);
  }
};

// One exact ray of the beam: the ray at the plane, T, and whether it passed.
bool trace_one(const Beam& b, double x0, double y0, optics::Ray<double>& ray, double& transmittance) {
  paths::PathState<double> st;
  st.ray = {x0, y0, b.options.dx, b.options.dy, +1};
  const paths::WalkStatus w = paths::walk(b.path, st, b.options.lambda_nm, 0.0);
  ray = st.ray;
  transmittance = st.transmittance;
  return w.ok() && w.vignetted.ok();
}

} // namespace

double FluxImage::total() const {
  double s = 0.0;
  for (double f : flux) s += f;
  return s;
}

Beam build_beam(const LensSystem& lens, const BeamOptions& o) {
  if (o.degree < 1 || o.degree > poly::kMaxDegree - 2)
    throw std::invalid_argument("beam degree " + std::to_string(o.degree) + " is out of range (1.." +
                                std::to_string(poly::kMaxDegree - 2) + ")");
  if (!(o.dx * o.dx + o.dy * o.dy < 1.0)) throw std::invalid_argument("the beam direction needs dx^2 + dy^2 < 1");
  if (!(o.lambda_nm > 0.0)) throw std::invalid_argument("the wavelength must be positive (nm)");
  if (o.zoom < 0 || o.zoom >= lens.zoom_count())
    throw std::invalid_argument("zoom position " + std::to_string(o.zoom) + " is out of range (0.." +
                                std::to_string(lens.zoom_count() - 1) + ")");
  Beam b;
  b.options = o;
  if (b.options.radius_mm <= 0.0) b.options.radius_mm = lens.surfaces.front().semi_aperture;
  if (!(b.options.radius_mm > 0.0) || !std::isfinite(b.options.radius_mm))
    throw std::invalid_argument("the beam needs a radius: the first surface has no semi-aperture, give one");
  b.lens = std::make_shared<const LensSystem>(lens);
  paths::PathOptions po;
  po.zoom = o.zoom;
  b.path = paths::image_path(*b.lens, po);
  for (auto e = b.path.path.events.rbegin(); e != b.path.path.events.rend(); ++e)
    if (e->kind == optics::EventKind::Propagate) {
      e->distance += o.plane_mm;
      b.plane_z_mm = e->distance;
      break;
    }
  if (!(b.plane_z_mm > 0.0))
    throw std::invalid_argument("the beam's plane lies in front of the last vertex (" + std::to_string(b.plane_z_mm) +
                                " mm behind it)");

  const auto table = poly::MonomialTable::get(2, o.degree);
  const double r = b.options.radius_mm;
  optics::Ray<Tps> ray;
  ray.x = r * Tps::variable(table, 0);
  ray.y = r * Tps::variable(table, 1);
  ray.dx = o.dx + Tps(table);
  ray.dy = o.dy + Tps(table);
  ray.direction = +1;
  const Tps lambda = o.lambda_nm + Tps(table);
  BeamWalk walk{b.path, lambda, 1.0 + Tps(table), {}};
  const optics::TraceStatus s = optics::transfer(b.path.path, ray, lambda, Tps(table), walk);
  if (!s.ok()) throw std::invalid_argument("the beam's central ray " + optics::describe(s));
  auto lifted = [&](const Tps& t) { return t.has_table() ? t : t + Tps(table); };
  std::vector<Tps> outs = {lifted(ray.x), lifted(ray.y), lifted(ray.dx), lifted(ray.dy), lifted(walk.transmittance)};
  std::vector<std::string> names = {POLYC_OUTPUT_X, POLYC_OUTPUT_Y, POLYC_OUTPUT_DX, POLYC_OUTPUT_DY, POLYC_OUTPUT_T};
  for (std::size_t k = 0; k < walk.apertures.size(); ++k) {
    outs.push_back(lifted(walk.apertures[k]));
    names.push_back("aperture_pass" + std::to_string(k + 1));
  }
  const std::vector<poly::Variable> inputs = {{POLYC_INPUT_X, 0.0, r}, {POLYC_INPUT_Y, 0.0, r}};
  poly::PolySystem sys = poly::to_poly_system(poly::TpsSystem(outs), "beam", inputs, names);
  sys.degree = o.degree;
  b.first_aperture = 5;
  b.first_derivative = sys.outputs.size();
  b.system = codegen::with_derivatives(sys, {POLYC_OUTPUT_X, POLYC_OUTPUT_Y, POLYC_OUTPUT_DX, POLYC_OUTPUT_DY},
                                       {POLYC_INPUT_X, POLYC_INPUT_Y});
  return b;
}

BeamHit beam_polynomial(const Beam& b, double x0, double y0) {
  thread_local std::vector<double> out;
  out.resize(b.system.outputs.size());
  const double in[2] = {x0, y0};
  poly::evaluate(b.system, in, out.data());
  BeamHit h;
  h.x = out[0], h.y = out[1], h.dx = out[2], h.dy = out[3], h.transmittance = out[4];
  h.passed = x0 * x0 + y0 * y0 <= b.options.radius_mm * b.options.radius_mm;
  for (std::size_t k = b.first_aperture; k < b.first_derivative; ++k) h.passed = h.passed && out[k] <= 1.0;
  const double* d = out.data() + b.first_derivative;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      h.position_jacobian[i][j] = d[2 * i + j];
      h.direction_jacobian[i][j] = d[4 + 2 * i + j];
    }
  return h;
}

BeamHit beam_exact(const Beam& b, double x0, double y0, double step) {
  BeamHit h;
  optics::Ray<double> ray;
  h.passed = trace_one(b, x0, y0, ray, h.transmittance) &&
             x0 * x0 + y0 * y0 <= b.options.radius_mm * b.options.radius_mm;
  h.x = ray.x, h.y = ray.y, h.dx = ray.dx, h.dy = ray.dy;
  if (!h.passed) return h;
  for (int j = 0; j < 2; ++j) {
    // At a rim the outer neighbour may be blocked by the aperture test alone: the optics still
    // follow it, so the difference stays the derivative of the smooth map.
    optics::Ray<double> plus, minus;
    double t = 0;
    trace_one(b, x0 + (j == 0 ? step : 0), y0 + (j == 1 ? step : 0), plus, t);
    trace_one(b, x0 - (j == 0 ? step : 0), y0 - (j == 1 ? step : 0), minus, t);
    h.position_jacobian[0][j] = (plus.x - minus.x) / (2 * step);
    h.position_jacobian[1][j] = (plus.y - minus.y) / (2 * step);
    h.direction_jacobian[0][j] = (plus.dx - minus.dx) / (2 * step);
    h.direction_jacobian[1][j] = (plus.dy - minus.dy) / (2 * step);
  }
  return h;
}

BeamHit propagate(const BeamHit& h, double dz) {
  BeamHit p = h;
  const double cz = std::sqrt(std::max(1e-300, 1.0 - h.dx * h.dx - h.dy * h.dy));
  p.x = h.x + dz * h.dx / cz;
  p.y = h.y + dz * h.dy / cz;
  for (int j = 0; j < 2; ++j) {
    const double dcz = -(h.dx * h.direction_jacobian[0][j] + h.dy * h.direction_jacobian[1][j]) / cz;
    // ∂(dx/dz) = (∂dx · dz − dx · ∂dz) / dz²
    p.position_jacobian[0][j] += dz * (h.direction_jacobian[0][j] * cz - h.dx * dcz) / (cz * cz);
    p.position_jacobian[1][j] += dz * (h.direction_jacobian[1][j] * cz - h.dy * dcz) / (cz * cz);
  }
  return p;
}

namespace {

// The stratified entrance points of the beam: cells of a grid over the disk's bounding square
// whose jittered point lies inside the disk.
std::vector<std::array<double, 2>> beam_points(double radius, int across, unsigned seed, double& cell) {
  cell = 2 * radius / across;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::array<double, 2>> p;
  for (int j = 0; j < across; ++j)
    for (int i = 0; i < across; ++i) {
      const double jx = seed ? unit(rng) : 0.5, jy = seed ? unit(rng) : 0.5;
      const double x = -radius + (i + jx) * cell, y = -radius + (j + jy) * cell;
      if (x * x + y * y <= radius * radius) p.push_back({x, y});
    }
  return p;
}

BeamHit evaluate(const Beam& b, BeamEvaluator e, double x0, double y0, double cell) {
  return e == BeamEvaluator::Polynomial ? beam_polynomial(b, x0, y0)
                                        : beam_exact(b, x0, y0, std::min(1e-4, 1e-2 * cell));
}

// A normalized Gaussian footprint over the pixels of its 3-sigma box; returns false when the box
// was cut at max_radius.
bool splat_gaussian(FluxImage& img, double px, double py, double sxx, double sxy, double syy, double value,
                    int max_radius, double& inside) {
  const double det = sxx * syy - sxy * sxy;
  const double ixx = syy / det, ixy = -sxy / det, iyy = sxx / det;
  const int rx = int(std::ceil(3.0 * std::sqrt(sxx))), ry = int(std::ceil(3.0 * std::sqrt(syy)));
  const bool clipped = rx > max_radius || ry > max_radius;
  const int hx = std::min(rx, max_radius), hy = std::min(ry, max_radius);
  const int ci = int(std::floor(px)), cj = int(std::floor(py));
  thread_local std::vector<double> w;
  w.assign(std::size_t(2 * hx + 1) * std::size_t(2 * hy + 1), 0.0);
  double sum = 0.0;
  for (int dj = -hy; dj <= hy; ++dj)
    for (int di = -hx; di <= hx; ++di) {
      const double ex = ci + di + 0.5 - px, ey = cj + dj + 0.5 - py;
      const double q = ixx * ex * ex + 2 * ixy * ex * ey + iyy * ey * ey;
      const double v = q < 9.0 ? std::exp(-0.5 * q) : 0.0;
      w[std::size_t(dj + hy) * std::size_t(2 * hx + 1) + std::size_t(di + hx)] = v;
      sum += v;
    }
  if (!(sum > 0.0)) { // narrower than a pixel centre: all into the pixel it lands in
    if (ci >= 0 && ci < img.width && cj >= 0 && cj < img.height) img.at(ci, cj) += value, inside += value;
    return clipped;
  }
  for (int dj = -hy; dj <= hy; ++dj)
    for (int di = -hx; di <= hx; ++di) {
      const int i = ci + di, j = cj + dj;
      if (i < 0 || i >= img.width || j < 0 || j >= img.height) continue;
      const double v = value * w[std::size_t(dj + hy) * std::size_t(2 * hx + 1) + std::size_t(di + hx)] / sum;
      img.at(i, j) += v;
      inside += v;
    }
  return clipped;
}

} // namespace

SplatReport splat_beam(const Beam& b, BeamEvaluator e, double shift, FluxImage& img, const SplatOptions& o) {
  if (o.rays_across < 1) throw std::invalid_argument("the beam needs at least one ray across");
  SplatReport rep;
  double cell = 0.0;
  const auto points = beam_points(b.options.radius_mm, o.rays_across, o.seed, cell);
  rep.rays = points.size();
  const double flux = rep.beam_flux / double(points.size());
  const double min2 = o.min_sigma_px * o.min_sigma_px;
  // A uniform cell of side c has variance c²/12 per axis; mapped by J it becomes J (c²/12) Jᵀ.
  const double cell_var = o.filter_scale * o.filter_scale * cell * cell / 12.0;
  for (const auto& p : points) {
    const BeamHit h = propagate(evaluate(b, e, p[0], p[1], cell), shift);
    if (!h.passed || !std::isfinite(h.x) || !std::isfinite(h.y)) continue;
    ++rep.passed;
    const double value = flux * h.transmittance;
    rep.transmitted += value;
    const double px = (h.x - img.x_min) / img.pitch_x, py = (h.y - img.y_min) / img.pitch_y;
    if (!o.jacobian_filter) {
      const int i = int(std::floor(px)), j = int(std::floor(py));
      if (i >= 0 && i < img.width && j >= 0 && j < img.height) img.at(i, j) += value, rep.splatted += value;
      continue;
    }
    const double(&J)[2][2] = h.position_jacobian;
    const double a = J[0][0] / img.pitch_x, bb = J[0][1] / img.pitch_x, c = J[1][0] / img.pitch_y,
                 d = J[1][1] / img.pitch_y;
    const double sxx = cell_var * (a * a + bb * bb) + min2, sxy = cell_var * (a * c + bb * d),
                 syy = cell_var * (c * c + d * d) + min2;
    if (splat_gaussian(img, px, py, sxx, sxy, syy, value, o.max_radius_px, rep.splatted)) ++rep.clipped;
  }
  return rep;
}

BeamWaist beam_waist(const Beam& b, BeamEvaluator e, int rays_across) {
  double cell = 0.0;
  const auto points = beam_points(b.options.radius_mm, rays_across, 0, cell);
  struct R {
    double x, y, tx, ty, w;
  };
  std::vector<R> rays;
  double W = 0, mx = 0, my = 0, mtx = 0, mty = 0;
  for (const auto& p : points) {
    const BeamHit h = evaluate(b, e, p[0], p[1], cell);
    if (!h.passed) continue;
    const double cz = std::sqrt(1.0 - h.dx * h.dx - h.dy * h.dy);
    const R r{h.x, h.y, h.dx / cz, h.dy / cz, h.transmittance};
    rays.push_back(r);
    W += r.w, mx += r.w * r.x, my += r.w * r.y, mtx += r.w * r.tx, mty += r.w * r.ty;
  }
  BeamWaist out;
  out.rays = rays.size();
  if (rays.empty() || !(W > 0)) return out;
  mx /= W, my /= W, mtx /= W, mty /= W;
  // rms²(s) = Σ w |a + s t|² / W about the centroid (a, t the offsets): least at s = −<a·t>/<t·t>.
  double at = 0, tt = 0, aa = 0;
  for (const R& r : rays) {
    const double ax = r.x - mx, ay = r.y - my, tx = r.tx - mtx, ty = r.ty - mty;
    at += r.w * (ax * tx + ay * ty), tt += r.w * (tx * tx + ty * ty), aa += r.w * (ax * ax + ay * ay);
  }
  const double s = tt > 0 ? -at / tt : 0.0;
  out.z_mm = b.plane_z_mm + s;
  out.rms_mm = std::sqrt(std::max(0.0, (aa + 2 * s * at + s * s * tt) / W));
  return out;
}

double axis_crossing_mm(const Beam& b, double height) {
  paths::PathState<double> st;
  st.ray = {height, 0.0, b.options.dx, b.options.dy, +1};
  const paths::WalkStatus w = paths::walk(b.path, st, b.options.lambda_nm, 0.0);
  if (!w.ok() || st.ray.dx == 0.0) return NAN;
  const double cz = std::sqrt(1.0 - st.ray.dx * st.ray.dx - st.ray.dy * st.ray.dy);
  return b.plane_z_mm - st.ray.x * cz / st.ray.dx;
}

FluxImage side_view(const Beam& b, BeamEvaluator e, double z_min, double z_max, double x_half, int width, int height,
                    int rays) {
  if (width < 1 || height < 1 || rays < 1 || !(z_max > z_min) || !(x_half > 0))
    throw std::invalid_argument("the side view needs a positive size, z range and ray count");
  FluxImage img(width, height, z_min, -x_half, (z_max - z_min) / width, 2 * x_half / height);
  const double r = b.options.radius_mm, h = 2 * r / rays;
  const double flux = 1.0 / rays;
  for (int k = 0; k < rays; ++k) {
    const double x0 = -r + (k + 0.5) * h;
    const BeamHit hit = evaluate(b, e, x0, 0.0, h);
    if (!hit.passed) continue;
    for (int i = 0; i < width; ++i) {
      const double z = z_min + (i + 0.5) * img.pitch_x;
      const BeamHit p = propagate(hit, z - b.plane_z_mm);
      const double py = (p.x - img.y_min) / img.pitch_y;
      // The fan's neighbourhood: spacing h mapped by ∂x/∂x0, as a Gaussian of that variance.
      const double sigma = std::max(0.5, std::abs(p.position_jacobian[0][0]) * h / std::sqrt(12.0) / img.pitch_y);
      const int lo = std::max(0, int(std::floor(py - 3 * sigma))),
                hi = std::min(height - 1, int(std::floor(py + 3 * sigma)));
      if (lo > hi) continue;
      // The normalization over the whole footprint (also what falls outside the view): summed
      // for narrow ones; for wide ones the unit-spaced sum over ±3σ, σ√(2π) erf(3/√2), to 1e-8.
      double sum = 0;
      if (sigma > 4.0) {
        sum = sigma * std::sqrt(2 * std::numbers::pi) * std::erf(3.0 / std::numbers::sqrt2);
      } else {
        for (int j = int(std::floor(py - 3 * sigma)); j <= int(std::floor(py + 3 * sigma)); ++j) {
          const double t = (j + 0.5 - py) / sigma;
          sum += std::exp(-0.5 * t * t);
        }
      }
      for (int j = lo; j <= hi; ++j) {
        const double t = (j + 0.5 - py) / sigma;
        img.at(i, j) += flux * hit.transmittance * std::exp(-0.5 * t * t) / sum;
      }
    }
  }
  return img;
}

} // namespace polyc::camera
