// MonomialTree: the shared monomial products of a pattern as a tree rooted at the constant 1;
// every node is its parent times one input, so each monomial costs one multiply. Visiting it depth
// first keeps only the current product chain live next to the output accumulators.
#pragma once
#include "compiler/poly/poly_system.h"

#include <cstddef>
#include <vector>

namespace polyc::codegen {

struct Pattern;

struct MonomialNode {
  poly::Exponents exponents{};
  int degree = 0;
  int parent = -1;   // -1 for the root (the constant monomial)
  int variable = -1; // this = parent * u[variable]
  std::vector<int> children;
  // Terms that use this monomial: (output, index of the term in the kernel's table order).
  struct Use {
    int output;
    int term;
  };
  std::vector<Use> uses;
};

class MonomialTree {
public:
  MonomialTree() = default;
  explicit MonomialTree(const Pattern& pattern);

  const std::vector<MonomialNode>& nodes() const { return nodes_; }
  // Nodes in depth-first order (node 0, the root, first).
  const std::vector<int>& depth_first() const { return dfs_; }
  // The order the kernels emit the monomials and their multiply-adds in: every node after its
  // parent (the root first), the monomials that feed the same outputs spread evenly through the
  // walk instead of in runs (see monomial_tree.cpp).
  const std::vector<int>& emission_order() const { return emission_; }
  // Multiplications per ray: nodes of degree >= 2 (degree-1 nodes are the inputs themselves).
  std::size_t multiplies() const;
  std::size_t monomials() const { return nodes_.size() - 1; }

private:
  std::vector<int> spread_by_outputs() const;
  std::vector<MonomialNode> nodes_;
  std::vector<int> dfs_;
  std::vector<int> emission_;
};

} // namespace polyc::codegen
