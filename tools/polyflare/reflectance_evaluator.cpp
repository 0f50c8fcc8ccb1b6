// Render-time reflectances (reflectance_evaluator.h): the paths stage's Fresnel code in double.
#include "tools/polyflare/reflectance_evaluator.h"

#include "compiler/paths/walk.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

namespace polyc::flare::tool {
namespace {
// A polynomial cosine of incidence near or below 0 is the polynomial far outside where it holds
// (a ray that would meet the surface from behind or at grazing): R would go to 1 there and
// light up rays exact tracing does not carry, so such rays are invalid, like a non-finite output.
constexpr float kMinCos = 0.05f;
} // namespace

ReflectanceEvaluator::ReflectanceEvaluator(std::unique_ptr<PathEvaluator> base,
                                           const std::vector<paths::LightPath>& paths, double fixed_lambda_nm)
    : base_(std::move(base)), fixed_lambda_nm_(fixed_lambda_nm) {
  static std::atomic<std::uint64_t> next_id{1};
  id_ = next_id++;
  for (std::size_t k = 0; k < base_->path_count(); ++k) {
    PathInfo info = base_->path(k);
    std::array<Reflection, 2> refl{};
    if (info.split_reflectance) {
      const auto it = std::find_if(paths.begin(), paths.end(),
                                   [&](const paths::LightPath& p) { return p.path.name == info.name; });
      if (it == paths.end()) throw std::invalid_argument("path " + info.name + ": no light path of that name");
      int found = 0;
      for (std::size_t e = 0; e < it->path.events.size(); ++e)
        if (it->path.events[e].kind == optics::EventKind::Reflect) {
          if (found == 2) throw std::invalid_argument("path " + info.name + ": more than two reflections");
          refl[std::size_t(found++)] = {&it->path.events[e], it->beyond[e]};
        }
      if (found != 2) throw std::invalid_argument("path " + info.name + ": a ghost needs two reflections");
      info.split_reflectance = false;
      ++split_;
    }
    info_.push_back(info);
    reflections_.push_back(refl);
  }
}

double ReflectanceEvaluator::reflectance(std::size_t index, int k, double cos_incidence, double lambda_nm) const {
  const Reflection& r = reflections_[index][std::size_t(k)];
  const double n1 = optics::index_of(r.event->before, lambda_nm), n2 = optics::index_of(r.beyond, lambda_nm);
  return paths::reflectance(cos_incidence, n1, n2, paths::coating_of(*r.event), lambda_nm);
}

void ReflectanceEvaluator::evaluate(std::size_t index, const RayBatch& rays, const PathOutputs& out) const {
  if (!base_->path(index).split_reflectance) return base_->evaluate(index, rays, out);
  thread_local std::vector<float> cos;
  const std::size_t n = rays.count;
  cos.resize(2 * n);
  PathOutputs o = out;
  o.reflection_cos[0] = cos.data(), o.reflection_cos[1] = cos.data() + n;
  base_->evaluate(index, rays, o);
  const bool ray_nm = info_[index].uses_wavelength && rays.lambda_nm;
  // A batch at one wavelength (the raster's): R(cos) tabulated at that wavelength and
  // interpolated linearly, 512 intervals over [0, 1] (R is smooth in cos; the error is ~1e-5 of
  // R), instead of two thin-film stacks per ray; the table stays for the next batch.
  const bool one_nm = n >= 512 && (!ray_nm || std::all_of(rays.lambda_nm, rays.lambda_nm + n,
                                                          [&](float l) { return l == rays.lambda_nm[0]; }));
  if (one_nm) {
    constexpr int kTable = 512;
    struct Cache {
      std::uint64_t owner = 0;
      std::size_t index = 0;
      double nm = 0;
      std::vector<double> table[2];
    };
    thread_local Cache cache;
    const double nm = ray_nm ? double(rays.lambda_nm[0]) : fixed_lambda_nm_;
    if (cache.owner != id_ || cache.index != index || cache.nm != nm) {
      for (int k = 0; k < 2; ++k) {
        cache.table[k].resize(kTable + 1);
        for (int i = 0; i <= kTable; ++i)
          cache.table[k][std::size_t(i)] = reflectance(index, k, double(i) / kTable, nm);
      }
      cache.owner = id_, cache.index = index, cache.nm = nm;
    }
    auto lookup = [&](int k, float c) {
      const double u = std::clamp(double(c), 0.0, 1.0) * kTable;
      const int i = std::min(int(u), kTable - 1);
      const std::vector<double>& t = cache.table[k];
      return t[std::size_t(i)] + (u - i) * (t[std::size_t(i) + 1] - t[std::size_t(i)]);
    };
    for (std::size_t r = 0; r < n; ++r) {
      if (!out.valid[r]) continue;
      if (!(cos[r] > kMinCos && cos[n + r] > kMinCos)) {
        out.valid[r] = 0;
        continue;
      }
      out.transmittance[r] = float(double(out.transmittance[r]) * lookup(0, cos[r]) * lookup(1, cos[n + r]));
      if (!std::isfinite(out.transmittance[r])) out.valid[r] = 0;
    }
    return;
  }
  for (std::size_t r = 0; r < n; ++r) {
    if (!out.valid[r]) continue;
    if (!(cos[r] > kMinCos && cos[n + r] > kMinCos)) {
      out.valid[r] = 0;
      continue;
    }
    const double nm = ray_nm ? double(rays.lambda_nm[r]) : fixed_lambda_nm_;
    // Polynomial cosines may stray past 1 near the axis: clamp to the physical range.
    const double c1 = std::clamp(double(cos[r]), 0.0, 1.0), c2 = std::clamp(double(cos[n + r]), 0.0, 1.0);
    const double t = double(out.transmittance[r]) * reflectance(index, 0, c1, nm) * reflectance(index, 1, c2, nm);
    out.transmittance[r] = float(t);
    if (!std::isfinite(out.transmittance[r])) out.valid[r] = 0;
  }
}

std::string ReflectanceEvaluator::describe() const {
  return base_->describe() + ", reflectances of " + std::to_string(split_) + " ghosts from the coatings at render time";
}

std::string ReflectanceEvaluator::describe_path(std::size_t index) const {
  std::string s = base_->describe_path(index);
  if (base_->path(index).split_reflectance)
    s += "  T = T_refract x R(cos_r1) at surface " + std::to_string(info_[index].ghost_j) + " x R(cos_r2) at surface " +
         std::to_string(info_[index].ghost_i) + ", each from its coating at the ray's wavelength\n";
  return s;
}

} // namespace polyc::flare::tool
