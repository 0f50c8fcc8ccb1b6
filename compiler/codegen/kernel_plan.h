// Kernel planning: which compiled structures (sparsity patterns) serve which paths, and the
// coefficient table of every path in its kernel's term order. LLVM-free: the IR builder, the C
// header writer and the OpenCL back end all read the same plan.
#pragma once
#include "compiler/codegen/horner_forest.h"
#include "compiler/codegen/monomial_tree.h"
#include "compiler/poly/poly_system.h"

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace polyc::codegen {

// The structure a kernel is specialized on: per output, the monomials it has, in graded order.
struct Pattern {
  int num_inputs = 0;
  int degree = 0;
  std::vector<std::vector<poly::Exponents>> outputs;

  std::size_t num_terms() const;
  bool operator==(const Pattern&) const = default;
};

// The pattern of a system (its nonzero terms; duplicates of a monomial are summed).
Pattern pattern_of(const poly::PolySystem& system);
// Terms of the union of two patterns with the same shape (inputs, outputs).
std::size_t union_terms(const Pattern& a, const Pattern& b);
Pattern pattern_union(const Pattern& a, const Pattern& b);

// How a kernel walks its terms: the shared monomial tree (a multiply per monomial, a multiply-add
// per term into one sum per output) or nested Horner tries per output (a multiply-add per node).
enum class Walk { monomials, horner };

struct KernelSpec {
  std::string name; // symbol-safe: "k0", "k1", ... or the path name when folded
  Pattern pattern;
  MonomialTree tree;
  Walk walk = Walk::monomials; // set by the code generator after planning
  HornerForest horner;         // built when walk is horner
  std::vector<int> paths;      // indices into the system list
  bool folded = false;         // coefficients are constants (exactly one path)
  unsigned accumulators = 1;   // partial sums per output (set by the code generator)
  bool multi_path = false;     // a many-paths entry (polyc_paths_fn) is compiled too
};

struct PathPlan {
  std::string name; // the system's name (may be empty)
  int kernel = 0;
  int nonzero_terms = 0;
  // 2 per input {1/scale, -offset/scale}, then one coefficient per kernel pattern term (zero
  // where the path lacks a term of the union pattern). Kept in double; narrowed when emitted.
  std::vector<double> table;
};

struct ModulePlan {
  std::vector<KernelSpec> kernels;
  std::vector<PathPlan> paths;
};

// Validate the systems (throws CodegenError naming the path) and group them into kernels.
ModulePlan plan_module(std::span<const poly::PolySystem> systems, bool fold_constants, double union_slack);

// The plan as text, one line per kernel (its pattern and cost) and one per path (its kernel), in
// plan order: the dump after the planning stage.
//   kernel k0 shared: 5 inputs, 9 outputs, degree 3, 144 terms [16 16 ...], 48 monomials, ...
//   path 0 'ghost_1_2' -> k0: 144 of 144 terms
std::string to_text(const ModulePlan& plan);

// FLOPs the generated code spends per ray for one kernel (normalization, monomial products,
// multiply-adds, combining partial sums).
unsigned flops_per_ray(const KernelSpec& kernel);

// Accumulators per output that keep enough FMA chains in flight (about 8 in total).
unsigned auto_accumulators(int num_outputs);

// Graded order: total degree, then lexicographic with the first variable most significant
// (the order of compiler/poly's MonomialTable).
bool graded_less(const poly::Exponents& a, const poly::Exponents& b, int num_inputs);
int total_degree(const poly::Exponents& e, int num_inputs);

} // namespace polyc::codegen
