// In-memory target: the pipeline's objects linked by ORC LLJIT inside this process, wrapped as a
// runtime::Module so hosts see the same interface as for a dlopen'ed shared object.
#include "compiler/codegen/codegen.h"
#include "compiler/codegen/pipeline.h"

#include <llvm/ExecutionEngine/Orc/ExecutionUtils.h>
#include <llvm/ExecutionEngine/Orc/LLJIT.h>
#include <llvm/Support/SmallVectorMemoryBuffer.h>

namespace polyc::codegen {

namespace {
std::string message(llvm::Error e) { return llvm::toString(std::move(e)); }
} // namespace

runtime::Module compile_jit(std::span<const poly::PolySystem> systems, const Options& options, CompileReport* report) {
  CompileReport local;
  CompileReport& r = report ? *report : local;
  Pipeline pipeline(systems, options, &r);
  auto objects = pipeline.objects(std::max(1u, options.threads));

  std::uint64_t t0 = now_ns(), c0 = thread_cpu_ns();
  auto jit = llvm::orc::LLJITBuilder().create();
  if (!jit) throw CodegenError("cannot start the JIT: " + message(jit.takeError()));
  std::shared_ptr<llvm::orc::LLJIT> owner(std::move(*jit));
  // memset/memcpy, should the code generator ever call them.
  auto process = llvm::orc::DynamicLibrarySearchGenerator::GetForCurrentProcess(
      owner->getDataLayout().getGlobalPrefix());
  if (!process) throw CodegenError("JIT: " + message(process.takeError()));
  owner->getMainJITDylib().addGenerator(std::move(*process));
  for (std::size_t i = 0; i < objects.size(); ++i) {
    auto buffer = std::make_unique<llvm::SmallVectorMemoryBuffer>(
        std::move(objects[i]), options.module_name + "." + std::to_string(i) + ".o", false);
    if (llvm::Error e = owner->addObjectFile(std::move(buffer)))
      throw CodegenError("JIT: cannot add object: " + message(std::move(e)));
  }
  auto entry = owner->lookup(POLYC_MODULE_SYMBOL);
  if (!entry) throw CodegenError("JIT: cannot link the module: " + message(entry.takeError()));
  auto fn = entry->toPtr<polyc_module_fn>();
  const polyc_module* info = fn();
  r.times.link += cpu_seconds_since(c0);
  r.times.total += seconds_since(t0);
  return runtime::Module::adopt(info, std::static_pointer_cast<void>(owner), "jit:" + options.module_name);
}

} // namespace polyc::codegen
