// The compile pipeline shared by every CPU target: plan → IR (one LLVMContext per module, modules
// built, optimized and lowered in parallel) → object buffers or text. Internal to codegen.
#pragma once
#include "compiler/codegen/codegen.h"
#include "compiler/codegen/kernel_plan.h"

#include <llvm/ADT/SmallVector.h>

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace llvm {
class Module;
class TargetMachine;
} // namespace llvm

namespace polyc::codegen {

struct ResolvedTarget {
  std::string triple, cpu, features;
  unsigned vector_width = 1;
  TargetDescription description;
};

ResolvedTarget resolve_target(const Options& options);
// Sets k.walk (and its Horner forest) from Options::walk for a planned kernel: automatic takes the
// Horner walk where the kernel is tiled on `t`, nesting is no more operations, and no many-paths
// entry for several paths is at stake; Horner drops the many-paths entry, which walks the monomials.
void choose_walk(const TargetDescription& t, const Options& options, KernelSpec& k);
std::unique_ptr<llvm::TargetMachine> make_target_machine(const ResolvedTarget& target, const Options& options);

class Pipeline {
public:
  Pipeline(std::span<const poly::PolySystem> systems, const Options& options, CompileReport* report);
  ~Pipeline();

  // ELF objects of the module split into about `partitions` parts (compiled on options.threads).
  std::vector<llvm::SmallVector<char, 0>> objects(std::size_t partitions);
  // Everything in one module: LLVM IR text, assembly, or one object's bytes.
  std::string single(EmitKind kind);

  const ResolvedTarget& target() const { return target_; }
  // The plan as the code generator will lower it (to_text(ModulePlan) with the target, the
  // accumulators, the many-paths entries and how each kernel is split into functions).
  std::string describe_plan() const;
  CompileReport& report() { return *report_; }

private:
  struct Item;
  std::vector<Item> items(bool typed_tables = false) const;
  std::span<const poly::PolySystem> systems_;
  Options options_;
  ResolvedTarget target_;
  ModulePlan plan_;
  CompileReport own_report_;
  CompileReport* report_;
};

// LLVM's default -O<level> IR pipeline (nothing at 0). tm: the target's cost model, or null for
// target-independent IR (SPIR for PoCL, which optimizes it again).
void optimize(llvm::Module& m, llvm::TargetMachine* tm, int level);

// Seconds since `start` on the steady clock (wall time).
double seconds_since(std::uint64_t start_ns);
std::uint64_t now_ns();
// CPU time of the calling thread: stage times are CPU seconds, so that they add up over the
// worker threads and stay meaningful on a loaded machine.
std::uint64_t thread_cpu_ns();
double cpu_seconds_since(std::uint64_t start_ns);

} // namespace polyc::codegen
