// Fake ghosts (fake_flare.h): random coefficients for the Fig. 7 groups, evaluated in double.
#include "runtime/flare/fake_flare.h"

#include "runtime/flare/rng.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace polyc::flare {
namespace {

double uniform(Pcg32& r, double lo, double hi) { return lo + (hi - lo) * r.uniform(); }
double signed_magnitude(Pcg32& r, double lo, double hi) {
  // Log-uniform magnitude in [lo, hi], random sign.
  const double m = lo * std::pow(hi / lo, r.uniform());
  return r.uniform() < 0.5 ? -m : m;
}

// The four groups of Fig. 7 for the x output; y exchanges (rx, dx) with (ry, dy).
std::array<double, FakeGhost::kGroups> groups(double rx, double ry, double dx, double dy) {
  return {rx * (rx * rx + ry * ry),                           // barrel / pincushion
          3 * rx * dx * dx + 2 * ry * dx * dy + rx * dy * dy, // coma
          3 * rx * rx * dx + 2 * rx * ry * dy + ry * ry * dx, // field curvature
          dx * (dx * dx + dy * dy)};                          // spherical
}

} // namespace

std::vector<FakeGhost> random_fake_ghosts(std::uint64_t seed, int count) {
  if (count < 0 || count > 100000) throw std::invalid_argument("fake flare: ghost count must be 0..100000");
  std::vector<FakeGhost> out;
  for (int k = 0; k < count; ++k) {
    Pcg32 r = Pcg32::for_tile(seed, 0xfa4eULL, std::uint64_t(k));
    FakeGhost g;
    // Real ghosts are mostly defocused, some flipped, and lie on the line through the light's
    // image and the centre: size and place along that line.
    g.a = signed_magnitude(r, 0.04, 0.7);
    g.b = uniform(r, -3.0, 3.0);
    // A non-empty random subset of the groups; |α| up to 1.5 |a| so that some ghosts fold
    // (a + 3 α r² = 0 inside the pupil): the caustic-like rims of Fig. 10.
    unsigned mask = 0;
    while (mask == 0) mask = r.below(1u << FakeGhost::kGroups);
    for (int q = 0; q < FakeGhost::kGroups; ++q)
      g.alpha[std::size_t(q)] = (mask >> q & 1u) ? uniform(r, -1.5, 1.5) * std::abs(g.a) : 0.0;
    for (double& s : g.slope) s = uniform(r, -0.03, 0.03);
    g.stop_passes = r.uniform() < 0.5 ? 1 : 2;
    for (int p = 0; p < 2; ++p) g.m[std::size_t(p)] = uniform(r, 1.0, 1.6), g.e[std::size_t(p)] = uniform(r, -2.5, 2.5);
    g.t0 = 2e-5 * std::pow(30.0, r.uniform());
    g.tint_nm = uniform(r, 380, 780);
    g.tint_period_nm = uniform(r, 250, 500);
    g.tint_depth = uniform(r, 0.2, 0.9);
    out.push_back(g);
  }
  return out;
}

FakeFlareEvaluator::FakeFlareEvaluator(const PathEvaluator* base, const FakeFlareSettings& settings)
    : base_(base), settings_(settings), ghosts_(random_fake_ghosts(settings.seed, settings.ghosts)) {
  if (!(settings.entrance.radius > 0) || !(settings.field > 0) || !(settings.iris_radius_mm > 0) ||
      !(settings.sensor_half_width_mm > 0))
    throw std::invalid_argument("fake flare: entrance radius, field, iris radius and sensor width must be positive");
  if (base_)
    for (std::size_t k = 0; k < base_->path_count(); ++k)
      if (base_->path(k).ghost_i <= 0) base_paths_.push_back(k);
  for (std::size_t k = 0; k < ghosts_.size(); ++k) {
    PathInfo info;
    info.name = "fake_" + std::to_string(k + 1);
    info.ghost_i = info.ghost_j = int(k + 1);
    info.stop_passes = ghosts_[k].stop_passes;
    info.uses_wavelength = true;
    infos_.push_back(info);
  }
}

const PathInfo& FakeFlareEvaluator::path(std::size_t index) const {
  return index < base_paths_.size() ? base_->path(base_paths_[index]) : infos_[index - base_paths_.size()];
}

EntranceDisc FakeFlareEvaluator::entrance(std::size_t index) const {
  return index < base_paths_.size() ? base_->entrance(base_paths_[index]) : settings_.entrance;
}

void FakeFlareEvaluator::evaluate(std::size_t index, const RayBatch& rays, const PathOutputs& out) const {
  if (index < base_paths_.size()) return base_->evaluate(base_paths_[index], rays, out);
  const FakeGhost& g = ghosts_[index - base_paths_.size()];
  const EntranceDisc& d = settings_.entrance;
  const double h = settings_.sensor_half_width_mm, iris = settings_.iris_radius_mm;
  for (std::size_t k = 0; k < rays.count; ++k) {
    const double rx = (rays.x[k] - d.center_x) / d.radius, ry = (rays.y[k] - d.center_y) / d.radius;
    const double dx = rays.dx[k] / settings_.field, dy = rays.dy[k] / settings_.field;
    const double l = (rays.lambda_nm[k] - 580.0) / 200.0;
    auto c = [&](double v, int s) { return v * (1 + g.slope[std::size_t(s)] * l); };
    const auto gx = groups(rx, ry, dx, dy), gy = groups(ry, rx, dy, dx);
    double sx = c(g.a, 0) * rx + c(g.b, 1) * dx, sy = c(g.a, 0) * ry + c(g.b, 1) * dy;
    for (int q = 0; q < FakeGhost::kGroups; ++q) {
      const double a = c(g.alpha[std::size_t(q)], 2 + q);
      sx += a * gx[std::size_t(q)], sy += a * gy[std::size_t(q)];
    }
    out.sensor_x[k] = float(h * sx), out.sensor_y[k] = float(h * sy);
    for (int p = 0; p < g.stop_passes; ++p) {
      out.stop_x[p][k] = float(iris * (g.m[std::size_t(p)] * rx + g.e[std::size_t(p)] * dx));
      out.stop_y[p][k] = float(iris * (g.m[std::size_t(p)] * ry + g.e[std::size_t(p)] * dy));
    }
    const double phase = 2 * std::numbers::pi * (rays.lambda_nm[k] - g.tint_nm) / g.tint_period_nm;
    out.transmittance[k] = float(g.t0 * (1 + g.tint_depth * std::cos(phase)));
    out.valid[k] = 1;
  }
}

std::string FakeFlareEvaluator::describe() const {
  return "fake flare (seed " + std::to_string(settings_.seed) + ", " + std::to_string(ghosts_.size()) +
         " ghosts from the Fig. 7 term groups)" + (base_ ? ", the light's image by " + base_->describe() : "");
}

std::string FakeFlareEvaluator::describe_path(std::size_t index) const {
  if (index < base_paths_.size()) return base_->describe_path(base_paths_[index]);
  const FakeGhost& g = ghosts_[index - base_paths_.size()];
  static const char* names[] = {"radial", "coma", "curvature", "spherical"};
  std::string s = "path " + path(index).name + ": fake, a " + std::to_string(g.a) + ", b " + std::to_string(g.b);
  for (int q = 0; q < FakeGhost::kGroups; ++q)
    if (g.alpha[std::size_t(q)] != 0) s += ", " + std::string(names[q]) + " " + std::to_string(g.alpha[std::size_t(q)]);
  return s + ", " + std::to_string(g.stop_passes) + " stop passes\n";
}

} // namespace polyc::flare
