// SPIR module construction: the kernels of the plan wrapped for OpenCL, plus the module-level
// metadata a SPIR 1.2 consumer looks for.
#include "compiler/codegen/opencl/spir_module.h"

#include "compiler/codegen/cpu_kernel.h"
#include "compiler/codegen/opencl/work_item_kernel.h"
#include "compiler/codegen/pipeline.h"

#include <llvm/IR/Constants.h>
#include <llvm/IR/Metadata.h>

namespace polyc::codegen::opencl {

// The accumulator choice repeats Pipeline's (compiler/codegen/pipeline.cpp); the two must stay in
// step for device results to equal the JIT's bit for bit (the tests check that they do). A
// shared `assign_accumulators(ModulePlan&, unsigned)` in kernel_plan.h would remove the copy.
ModulePlan plan_device_code(std::span<const poly::PolySystem> systems, const DeviceOptions& options) {
  ModulePlan plan = plan_module(systems, options.shape == CodeShape::folded_constants, options.union_slack);
  for (KernelSpec& k : plan.kernels)
    k.accumulators = options.accumulators ? options.accumulators
                                          : auto_accumulators(static_cast<int>(k.pattern.outputs.size()));
  return plan;
}

namespace {

void add_version(llvm::Module& m, const char* name, unsigned major, unsigned minor) {
  llvm::LLVMContext& ctx = m.getContext();
  llvm::Type* i32 = llvm::Type::getInt32Ty(ctx);
  llvm::Metadata* v[] = {llvm::ConstantAsMetadata::get(llvm::ConstantInt::get(i32, major)),
                         llvm::ConstantAsMetadata::get(llvm::ConstantInt::get(i32, minor))};
  m.getOrInsertNamedMetadata(name)->addOperand(llvm::MDNode::get(ctx, v));
}

void add_strings(llvm::Module& m, const char* name, std::initializer_list<const char*> strings) {
  llvm::LLVMContext& ctx = m.getContext();
  std::vector<llvm::Metadata*> v;
  for (const char* s : strings) v.push_back(llvm::MDString::get(ctx, s));
  m.getOrInsertNamedMetadata(name)->addOperand(llvm::MDNode::get(ctx, v));
}

} // namespace

std::unique_ptr<llvm::Module> build_spir_module(llvm::LLVMContext& ctx, const ModulePlan& plan,
                                                const DeviceOptions& options) {
  auto m = std::make_unique<llvm::Module>(options.module_name, ctx);
  m->setTargetTriple(kSpirTriple);
  m->setDataLayout(kSpirDataLayout);
  const TargetDescription t = spir_target(options.precision, options.vector_width);
  for (const KernelSpec& k : plan.kernels) {
    KernelBody body(t, k, k.accumulators);
    std::vector<NodeRange> chunks = options.max_function_ops ? body.chunks(options.max_function_ops)
                                                             : std::vector<NodeRange>{};
    if (chunks.empty()) chunks.push_back({0, k.tree.emission_order().size()});
    std::span<const double> folded;
    if (k.folded) folded = plan.paths[k.paths.front()].table;
    emit_work_item_kernel(*m, t, k, body, chunks, folded);
    if (chunks.size() > 1)
      for (std::size_t c = 0; c < chunks.size(); ++c) {
        llvm::Function* chunk = body.emit_chunk_function(*m, chunk_symbol(k, c), chunks[c], folded);
        // Chunks are private to the program: no exported symbol in SPIR or SPIR-V.
        chunk->setVisibility(llvm::GlobalValue::DefaultVisibility);
        chunk->setLinkage(llvm::GlobalValue::InternalLinkage);
      }
  }
  // What clang-15 writes for `-cl-std=CL1.2 -emit-llvm -target spir64`.
  add_version(*m, "opencl.ocl.version", 1, 2);
  add_version(*m, "opencl.spir.version", 1, 2);
  m->getOrInsertNamedMetadata("opencl.used.extensions")->addOperand(llvm::MDNode::get(ctx, {}));
  if (options.precision == Precision::f64) add_strings(*m, "opencl.used.optional.core.features", {"cl_doubles"});
  else m->getOrInsertNamedMetadata("opencl.used.optional.core.features")->addOperand(llvm::MDNode::get(ctx, {}));
  m->getOrInsertNamedMetadata("opencl.compiler.options")->addOperand(llvm::MDNode::get(ctx, {}));
  add_strings(*m, "llvm.ident", {"polyc 0.1.0"});
  return m;
}

void optimize_spir_module(llvm::Module& m, int level) { optimize(m, nullptr, level); }

} // namespace polyc::codegen::opencl
