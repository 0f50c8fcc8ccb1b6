// PathEvaluator on an OpenCL device (`polyflare --device opencl`): the same PolySystems compiled
// to device code (SPIR, SPIR-V or OpenCL C, whichever the device takes best) and run through the
// runtime's executor, one launch per batch of rays. PoCL runs it on the CPU here.
#pragma once
#include "compiler/poly/poly_system.h"
#include "runtime/flare/path_evaluator.h"

#include <memory>
#include <string>
#include <vector>

namespace polyc::flare::tool {

class OpenClEvaluator : public PathEvaluator {
public:
  // device: the executor's device spec ("" the first device, "pocl", "0:1", ...). Throws
  // runtime::opencl::OpenCLError (no platform, build log) or std::invalid_argument.
  OpenClEvaluator(const std::vector<poly::PolySystem>& systems, const std::string& device);
  ~OpenClEvaluator() override;

  std::size_t path_count() const override;
  const PathInfo& path(std::size_t index) const override;
  EntranceDisc entrance(std::size_t index) const override;
  // Launches are serialized by the executor; the device parallelizes each one itself.
  void evaluate(std::size_t index, const RayBatch& rays, const PathOutputs& out) const override;
  std::string describe() const override;
  std::string describe_path(std::size_t index) const override;

  double build_seconds() const;

private:
  struct State;
  std::unique_ptr<State> state_;
};

} // namespace polyc::flare::tool
