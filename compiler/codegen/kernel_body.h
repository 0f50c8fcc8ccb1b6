// The target-agnostic IR of a kernel body: normalization of the inputs, the walk over
// shared monomials with multiply-adds into interleaved accumulators, and chunk functions for large
// kernels. Targets (CPU loop, OpenCL work-item) wrap it; internal to compiler/codegen.
#pragma once
#include "compiler/codegen/kernel_plan.h"
#include "compiler/codegen/target_description.h"

#include <llvm/IR/IRBuilder.h>
#include <llvm/IR/Module.h>

#include <span>
#include <string>
#include <utility>
#include <vector>

namespace polyc::codegen {

llvm::Type* scalar_type(llvm::LLVMContext& ctx, Precision p);
// <W x T>, or T when the width is 1.
llvm::Type* lane_type(llvm::LLVMContext& ctx, const TargetDescription& t);

// Where coefficient-table entries (normalization header included) come from.
class CoefficientSource {
public:
  virtual ~CoefficientSource() = default;
  // Entry `index` of the table, broadcast to the lane type.
  virtual llvm::Value* get(llvm::IRBuilder<>& b, std::size_t index) = 0;
};

// Loads from a table pointer at run time (the shared-structure shape).
class TableCoefficients final : public CoefficientSource {
public:
  TableCoefficients(const TargetDescription& t, llvm::Value* table) : target_(t), table_(table) {}
  llvm::Value* get(llvm::IRBuilder<>& b, std::size_t index) override;

private:
  TargetDescription target_;
  llvm::Value* table_;
};

// Constants folded into the code (the per-path shape).
class FoldedCoefficients final : public CoefficientSource {
public:
  FoldedCoefficients(const TargetDescription& t, std::span<const double> table) : target_(t), table_(table) {}
  llvm::Value* get(llvm::IRBuilder<>& b, std::size_t index) override;

private:
  TargetDescription target_;
  std::span<const double> table_;
};

// A contiguous range [begin, end) of a kernel's walk (KernelBody::walk_length).
using NodeRange = std::pair<std::size_t, std::size_t>;

// Symbols: the kernel entry and its chunk functions (shared by the CPU and OpenCL forms).
std::string kernel_symbol(const KernelSpec& k);
std::string chunk_symbol(const KernelSpec& k, std::size_t chunk);

class KernelBody {
public:
  KernelBody(const TargetDescription& t, const KernelSpec& kernel, unsigned accumulators)
      : target_(t), kernel_(kernel), accumulators_(accumulators) {}

  unsigned accumulators() const { return accumulators_; }
  std::size_t num_accumulator_slots() const { return kernel_.pattern.outputs.size() * accumulators_; }

  // u_i = p_i * (1/scale_i) + (-offset_i/scale_i), one multiply-add per input.
  std::vector<llvm::Value*> normalize(llvm::IRBuilder<>& b, std::span<llvm::Value* const> physical,
                                      CoefficientSource& c) const;
  // Accumulator slots (output-major, `accumulators()` per output) holding the constant terms.
  std::vector<llvm::Value*> start(llvm::IRBuilder<>& b, CoefficientSource& c) const;
  // Positions of the kernel's walk (KernelSpec::walk): the monomial tree's emission order, or the
  // Horner forest's units. NodeRanges index it.
  std::size_t walk_length() const;
  // Multiply-add every term of the walk's `range` into the slots. Monomials: ancestors of the first
  // node are recomputed, so ranges can be emitted in separate functions; Horner: each unit adds
  // its monomial times its subtree's value to its output's slot.
  void accumulate(llvm::IRBuilder<>& b, std::span<llvm::Value* const> u, NodeRange range, CoefficientSource& c,
                  std::vector<llvm::Value*>& slots) const;
  // The two halves of accumulate() for the many-paths kernel: the monomial values of `range`
  // (and their ancestors) once, then the multiply-adds of one path's terms with them.
  using MonomialValues = std::vector<llvm::Value*>; // by node id; null where not computed
  MonomialValues monomials(llvm::IRBuilder<>& b, std::span<llvm::Value* const> u, NodeRange range) const;
  void accumulate_terms(llvm::IRBuilder<>& b, const MonomialValues& values, NodeRange range, CoefficientSource& c,
                        std::vector<llvm::Value*>& slots) const;
  // accumulate_terms on two ray vectors at once, for the outputs marked in `group` only: each
  // coefficient is read once for both (one broadcast per two multiply-adds on AVX2).
  void accumulate_terms_pair(llvm::IRBuilder<>& b, const MonomialValues& values_a, const MonomialValues& values_b,
                             NodeRange range, CoefficientSource& c, const std::vector<bool>& group,
                             std::vector<llvm::Value*>& slots_a, std::vector<llvm::Value*>& slots_b) const;
  // Outputs that have a term in `range`.
  std::vector<bool> outputs_in(NodeRange range) const;
  // Ranges of the emission order with at most `max_monomials` monomials each.
  std::vector<NodeRange> monomial_blocks(unsigned max_monomials) const;

  // The outputs for one vector of rays from their physical inputs: normalize, then the monomial
  // tree inline (one chunk) or through the chunk functions, with u and the slots spilled to
  // u_mem / slot_mem (arrays of <W x T> the caller allocates; `table` is passed to the chunks),
  // then the sums. What the CPU loop and the OpenCL work item share. The chunk functions are
  // chunk_symbol(kernel, k) + `chunk_suffix`.
  std::vector<llvm::Value*> evaluate(llvm::IRBuilder<>& b, llvm::Module& m, std::span<llvm::Value* const> physical,
                                     CoefficientSource& c, const std::vector<NodeRange>& chunks, llvm::Value* u_mem,
                                     llvm::Value* slot_mem, llvm::Value* table,
                                     const std::string& chunk_suffix = "") const;

  // Sum the partial accumulators of each output.
  std::vector<llvm::Value*> finish(llvm::IRBuilder<>& b, const std::vector<llvm::Value*>& slots) const;

  // Ranges of the emission order of at most about `max_ops` operations each (one range when it fits).
  std::vector<NodeRange> chunks(unsigned max_ops) const;

  // A chunk as its own function: void name(ptr u, ptr slots, ptr table), reading the normalized
  // inputs and the slots from memory and storing the slots back. Internal calling convention.
  llvm::Function* emit_chunk_function(llvm::Module& m, const std::string& name, NodeRange range,
                                      std::span<const double> folded_table) const;
  // A chunk of the tiled CPU kernel: void name(ptr u, ptr slots, ptr vectors, ptr outputs, i64 ray),
  // its coefficients as vectors in the order of chunk_terms(range, first) (broadcast once per
  // tile). The first chunk starts the slots from the constant terms instead of reading them, the
  // last stores the sums to the output arrays at `ray` instead of the slots: fewer loads and
  // stores per ray vector, the limit of these kernels on Zen 3 (docs/BENCHMARKS.md, fifth pass).
  llvm::Function* emit_tiled_chunk_function(llvm::Module& m, const std::string& name, NodeRange range, bool first,
                                            bool last) const;
  // Table indices of the terms of `range`, in the order accumulate() reads them; with
  // `constants`, the constant terms first (in the order start() reads them).
  std::vector<std::size_t> chunk_terms(NodeRange range, bool constants = false) const;
  // The declaration (or definition) of a chunk function in `m`, for callers in other modules.
  llvm::Function* declare_chunk_function(llvm::Module& m, const std::string& name, bool tiled = false) const;

  // Multiply-add in the target's chosen form.
  llvm::Value* multiply_add(llvm::IRBuilder<>& b, llvm::Value* x, llvm::Value* y, llvm::Value* z) const;

private:
  // Horner: the value of node `id`'s subtree (its coefficient plus each child's input times the
  // child's value; children with children of their own first); a unit's value (its subtree's, or
  // its own coefficient), and sum + its monomial times that value (the monomial an input, or for
  // a split subtree a product shared within the range).
  using Products = std::vector<std::pair<poly::Exponents, llvm::Value*>>; // a range's monomials
  llvm::Value* horner_value(llvm::IRBuilder<>& b, std::span<llvm::Value* const> u, int id, CoefficientSource& c,
                            const Products& products) const;
  llvm::Value* unit_value(llvm::IRBuilder<>& b, std::span<llvm::Value* const> u, const HornerUnit& unit,
                          CoefficientSource& c, const Products& products) const;
  // The forest's products of two inputs (HornerForest::pair_products), formed where a range starts.
  Products pair_products(llvm::IRBuilder<>& b, std::span<llvm::Value* const> u) const;
  llvm::Value* add_unit(llvm::IRBuilder<>& b, std::span<llvm::Value* const> u, const HornerUnit& unit,
                        llvm::Value* value, Products& products, llvm::Value* sum) const;
  void emit_tiled_horner_chunk(llvm::IRBuilder<>& b, llvm::Function* f, NodeRange range, bool first, bool last) const;

  TargetDescription target_;
  const KernelSpec& kernel_;
  unsigned accumulators_;
};

// The calling convention id for internal helper functions of a target.
unsigned helper_calling_convention(const TargetDescription& t);

} // namespace polyc::codegen
