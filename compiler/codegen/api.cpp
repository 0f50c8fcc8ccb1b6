// Entry points of codegen.h that do not need their own file: inspection output, target queries.
#include "compiler/codegen/codegen.h"
#include "compiler/codegen/pipeline.h"

namespace polyc::codegen {

std::string emit(std::span<const poly::PolySystem> systems, const Options& options, EmitKind kind,
                 CompileReport* report) {
  Pipeline pipeline(systems, options, report);
  return pipeline.single(kind);
}

std::string describe_plan(std::span<const poly::PolySystem> systems, const Options& options) {
  return Pipeline(systems, options, nullptr).describe_plan();
}

unsigned resolve_vector_width(const Options& options) { return resolve_target(options).vector_width; }

unsigned vector_registers(const Options& options) { return resolve_target(options).description.vector_registers; }

std::string describe_target(const Options& options) {
  ResolvedTarget t = resolve_target(options);
  return t.cpu + " " + t.features;
}

} // namespace polyc::codegen
