// The reflectances of a ghost's two reflections evaluated at render time, exactly, from the
// coatings (compiler/paths/fresnel.h) at the cosines of incidence its polynomial gives. A
// multi-coated ghost's T is the product of two small reflectances with zeros in λ and angle,
// which a low-degree polynomial does not follow; the angles themselves are smooth. The wrapped
// evaluator's split_reflectance paths (T_refract, cos_r1, cos_r2) come out with the whole T.
#pragma once
#include "compiler/paths/light_paths.h"
#include "runtime/flare/path_evaluator.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace polyc::flare::tool {

class ReflectanceEvaluator : public PathEvaluator {
public:
  // `paths` (by name) give each split path's two reflecting events; they must outlive this.
  // Paths without a λ input were built at `fixed_lambda_nm`. Throws std::invalid_argument for a
  // split path with no light path of its name.
  ReflectanceEvaluator(std::unique_ptr<PathEvaluator> base, const std::vector<paths::LightPath>& paths,
                       double fixed_lambda_nm);

  std::size_t path_count() const override { return base_->path_count(); }
  const PathInfo& path(std::size_t index) const override { return info_[index]; }
  EntranceDisc entrance(std::size_t index) const override { return base_->entrance(index); }
  void evaluate(std::size_t index, const RayBatch& rays, const PathOutputs& out) const override;
  std::string describe() const override;
  std::string describe_path(std::size_t index) const override;

  // The unpolarized reflectance of path `index`'s reflection k (0: the first, at surface J) at
  // this cosine of incidence and wavelength.
  double reflectance(std::size_t index, int k, double cos_incidence, double lambda_nm) const;

private:
  struct Reflection {
    const optics::Event* event = nullptr;
    const Dispersion* beyond = nullptr; // the medium the reflection turns back from
  };
  std::unique_ptr<PathEvaluator> base_;
  std::vector<PathInfo> info_;
  std::vector<std::array<Reflection, 2>> reflections_; // per split path (others: empty events)
  int split_ = 0;
  double fixed_lambda_nm_;
  std::uint64_t id_; // names this evaluator in the per-thread table cache
};

} // namespace polyc::flare::tool
