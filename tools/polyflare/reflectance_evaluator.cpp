// Render-time reflectances (reflectance_evaluator.h): the paths stage's Fresnel code in double.
#include "tools/polyflare/reflectance_evaluator.h"

#include "compiler/paths/walk.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace polyc::flare::tool {

ReflectanceEvaluator::ReflectanceEvaluator(std::unique_ptr<PathEvaluator> base,
                                           const std::vector<paths::LightPath>& paths, double fixed_lambda_nm)
    : base_(std::move(base)), fixed_lambda_nm_(fixed_lambda_nm) {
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
  for (std::size_t r = 0; r < n; ++r) {
    if (!out.valid[r]) continue;
    const double nm = ray_nm ? double(rays.lambda_nm[r]) : fixed_lambda_nm_;
    // Polynomial cosines may stray past 1 near the axis or below 0 far out: clamp to the physical range.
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
