// The module descriptor in IR: coefficient tables, names, scaling and the function table laid out
// exactly as the structs of polyc/polyc.h, returned by the exported polyc_module_v2(). The same
// globals serve the JIT and the shared object, so both describe themselves identically.
#pragma once
#include "compiler/codegen/kernel_plan.h"
#include "compiler/codegen/target_description.h"

#include <llvm/IR/Module.h>

#include <span>
#include <string>

namespace polyc::codegen {

struct DescriptorInfo {
  std::string module_name, producer, target;
  Precision precision = Precision::f32;
  unsigned vector_width = 1;
  bool folded = false;
  bool typed_tables = false; // tables as float/double arrays (readable IR) rather than bytes
};

// Emits the descriptor and declares (does not define) every kernel entry it points to.
void emit_descriptor(llvm::Module& m, std::span<const poly::PolySystem> systems, const ModulePlan& plan,
                     const DescriptorInfo& info);

} // namespace polyc::codegen
