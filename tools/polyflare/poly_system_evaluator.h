// PathEvaluator over interpreted PolySystems (poly::evaluate, one ray at a time in double): the
// reference the JIT kernels are checked against (--backend interpreted), and the per-ghost degree
// choice's evaluator. It lives with the tool: the renderer (runtime/flare) needs only modules.
#pragma once
#include "compiler/poly/poly_system.h"
#include "runtime/flare/path_binding.h"
#include "runtime/flare/path_evaluator.h"

#include <map>
#include <string>
#include <vector>

namespace polyc::flare::tool {

// Reads a PolySystem's interface by names: inputs x, y, dx, dy and optionally lambda (nm);
// outputs x, y (sensor), stopK_x / stopK_y (K = 1..3) and T (missing T means 1).
// Other inputs (a zoom position, ...) take their values from `fixed_inputs`.
class PolySystemEvaluator : public PathEvaluator {
public:
  // Throws std::invalid_argument naming the system and the input/output it cannot map.
  explicit PolySystemEvaluator(std::vector<poly::PolySystem> systems, std::map<std::string, double> fixed_inputs = {});

  std::size_t path_count() const override { return paths_.size(); }
  const PathInfo& path(std::size_t index) const override { return paths_[index].binding.info; }
  EntranceDisc entrance(std::size_t index) const override { return paths_[index].binding.disc; }
  void evaluate(std::size_t index, const RayBatch& rays, const PathOutputs& out) const override;
  std::string describe() const override;
  std::string describe_path(std::size_t index) const override { return to_text(paths_[index].binding); }

  const poly::PolySystem& system(std::size_t index) const { return paths_[index].system; }

private:
  struct Compiled {
    poly::PolySystem system;
    PathBinding binding;
  };
  std::vector<Compiled> paths_;
};

} // namespace polyc::flare::tool
