// HornerForest: each output's terms nested Horner-fashion, one trie per output. A node is its
// parent times one input (or, where a prefix without a term is skipped, two); its value is its own
// coefficient plus, for each child, the input times the child's value, so every node costs one
// multiply-add and no product is formed on its own.
// Against the shared monomial tree (one multiply per monomial, one multiply-add per term) it does
// fewer operations (image path of degree 5: 1119 against 1449; the tessar's camera path at degree
// 7: 1057 against 1288), and its working set is the chain of open nodes, not one accumulator per
// output: on 16 vector registers that is what the tiled AVX2 kernels lack (docs/BENCHMARKS.md,
// seventh pass).
#pragma once
#include "compiler/poly/poly_system.h"

#include <cstddef>
#include <vector>

namespace polyc::codegen {

struct Pattern;

struct HornerNode {
  poly::Exponents exponents{};
  int variable = -1;         // this = parent * u[variable]; -1 for an output's root
  int variable2 = -1;        // >= 0: this = parent * u[variable2] * u[variable] (a prefix skipped)
  int term = -1;             // this monomial's term in the kernel's table order, -1 if it has none
  int size = 1;              // nodes in the subtree rooted here
  std::vector<int> children; // by the forest's variable order
};

// What one step of the walk adds to its output's sum: monomial(node) * value(node), or with
// `own_term_only` just monomial(node) * coefficient(node) (a node whose subtree was split into
// units of its children).
struct HornerUnit {
  int output = 0;
  int node = 0;
  bool own_term_only = false;
};

class HornerForest {
public:
  HornerForest() = default;
  // Subtrees larger than `max_unit_nodes` are split into their children's, so that chunks of the
  // walk can be cut near any size.
  HornerForest(const Pattern& pattern, int max_unit_nodes);

  const std::vector<HornerNode>& nodes() const { return nodes_; }
  // Per output the root (the constant monomial; its term, if any, starts the output's sum).
  const std::vector<int>& roots() const { return roots_; }
  // The walk: every unit of output 0, then of output 1, ...
  const std::vector<HornerUnit>& units() const { return units_; }
  // Output o's inputs from the outermost (its root's children) to the innermost variable.
  const std::vector<int>& variable_order(std::size_t o) const { return orders_[o]; }

  // Vector operations a unit costs: one multiply-add per node, one multiply per degree of its
  // monomial beyond the first (chunks cache these products).
  std::size_t unit_operations(const HornerUnit& u) const;
  // Multiply-adds and multiplies per ray of the whole walk: the units', and the products of two
  // inputs that skipped prefixes need (pair_products(), counted once, as the monomial walk counts
  // its products once: chunks form again those they use).
  std::size_t operations() const;
  // Of those, the plain multiplies (a node without a term of its own, the products).
  std::size_t multiplies() const;
  struct PairProduct {
    int first, second;           // inputs, first <= second
    poly::Exponents exponents{}; // u[first] * u[second]
  };
  std::vector<PairProduct> pair_products() const;
  // The pair product a node hangs from its parent by (node.variable2 >= 0).
  static poly::Exponents pair_exponents(const HornerNode& node);

private:
  std::vector<HornerNode> nodes_;
  std::vector<int> roots_;
  std::vector<HornerUnit> units_;
  std::vector<std::vector<int>> orders_;
};

} // namespace polyc::codegen
