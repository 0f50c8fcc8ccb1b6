// The paper's "fake flare" (Hullin et al. 2012, Fig. 10): ghosts that belong to no lens. Each is a
// degree-3 map of the reduced ray built from the radially symmetric term groups of the paper's
// Fig. 7 (barrel/pincushion, coma, field curvature, spherical) with random coefficients, a
// little spectral variation of every coefficient and a tinted transmittance; the iris clips it
// at one or two shifted stop passes. Deterministic for a seed. The renderer draws it like any path.
#pragma once
#include "runtime/flare/path_evaluator.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace polyc::flare {

struct FakeFlareSettings {
  std::uint64_t seed = 1;
  int ghosts = 32;
  EntranceDisc entrance{0.0, 0.0, 10.0}; // where the rays enter: r = (x, y) / radius
  double field = 0.15;                   // |dx|, |dy| that map to d = ±1
  double iris_radius_mm = 10.0;          // the stop passes are scaled to it
  double sensor_half_width_mm = 18.0;    // r' = ±1 lands at the frame's side
};

// One fake ghost: r'_x = H (a r_x + b d_x + Σ_g α_g G_g(r, d)), r'_y with x and y exchanged,
// every coefficient c(λ) = c (1 + s_c (λ − 580 nm) / 200 nm).
struct FakeGhost {
  enum Group { Radial, Coma, Curvature, Spherical, kGroups };
  double a = -0.3, b = 1.0;                // ghost size (and flip), its place on the light's line
  std::array<double, kGroups> alpha{};     // the Fig. 7 groups' coefficients (0: not used)
  std::array<double, 2 + kGroups> slope{}; // spectral slopes of a, b, α
  int stop_passes = 1;                     // the iris clips at (m r + e d) · iris radius
  std::array<double, 2> m{1.2, 1.2}, e{0.0, 0.0};
  double t0 = 1e-3, tint_nm = 550, tint_period_nm = 400, tint_depth = 0.5; // T(λ)
};

// The ghosts a seed gives: each uses a random non-empty subset of the four groups.
std::vector<FakeGhost> random_fake_ghosts(std::uint64_t seed, int count);

// The evaluator: `base`'s paths that are not ghosts (its image path, for the light's direct
// image and starburst) first, then the fake ghosts "fake_1" … (ghost_i = ghost_j = k: a ghost of
// no surface pair). `base`
// may be null and must outlive this.
class FakeFlareEvaluator : public PathEvaluator {
public:
  FakeFlareEvaluator(const PathEvaluator* base, const FakeFlareSettings& settings);

  std::size_t path_count() const override { return base_paths_.size() + ghosts_.size(); }
  const PathInfo& path(std::size_t index) const override;
  EntranceDisc entrance(std::size_t index) const override;
  void evaluate(std::size_t index, const RayBatch& rays, const PathOutputs& out) const override;
  std::string describe() const override;
  std::string describe_path(std::size_t index) const override;

  const std::vector<FakeGhost>& ghosts() const { return ghosts_; }

private:
  const PathEvaluator* base_;
  FakeFlareSettings settings_;
  std::vector<std::size_t> base_paths_;
  std::vector<FakeGhost> ghosts_;
  std::vector<PathInfo> infos_;
};

} // namespace polyc::flare
