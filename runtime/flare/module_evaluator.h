// PathEvaluator over a compiled polyc module (JIT in memory or a dlopen'ed .so): the fast back
// end. Only the C ABI is used, so this works with any module a polyc compiler produced.
#pragma once
#include "polyc/module.h"
#include "runtime/flare/path_binding.h"
#include "runtime/flare/path_evaluator.h"

#include <map>
#include <string>
#include <vector>

namespace polyc::flare {

// Paths and their interfaces are read by names, as for PolySystemEvaluator: inputs x, y, dx, dy,
// optional lambda, others from `fixed_inputs`; outputs x, y, stopK_x/y, optional T. `paths`
// selects module paths by name (empty: all of them, in module order).
class ModuleEvaluator : public PathEvaluator {
public:
  // Throws std::invalid_argument naming the path and the input/output it cannot map, or a
  // module that does not evaluate float.
  ModuleEvaluator(runtime::Module module, const std::vector<std::string>& paths = {},
                  std::map<std::string, double> fixed_inputs = {});

  std::size_t path_count() const override { return paths_.size(); }
  const PathInfo& path(std::size_t index) const override { return paths_[index].binding.info; }
  EntranceDisc entrance(std::size_t index) const override { return paths_[index].binding.disc; }
  void evaluate(std::size_t index, const RayBatch& rays, const PathOutputs& out) const override;
  std::string describe() const override;
  std::string describe_path(std::size_t index) const override { return to_text(paths_[index].binding); }

private:
  struct Bound {
    const polyc_path* path = nullptr;
    PathBinding binding;
  };
  runtime::Module module_;
  std::vector<Bound> paths_;
};

} // namespace polyc::flare
