// Building the shared monomial tree: parents are chosen among monomials the pattern already has,
// so intermediate products appear only where no used monomial divides the next one.
#include "compiler/codegen/monomial_tree.h"

#include "compiler/codegen/kernel_plan.h"

#include <algorithm>
#include <map>

namespace polyc::codegen {

namespace {
struct ExponentsLess {
  bool operator()(const poly::Exponents& a, const poly::Exponents& b) const { return a < b; }
};
} // namespace

MonomialTree::MonomialTree(const Pattern& pattern) {
  const int n = pattern.num_inputs;
  std::map<poly::Exponents, std::vector<MonomialNode::Use>, ExponentsLess> used;
  int term = 0;
  for (int o = 0; o < static_cast<int>(pattern.outputs.size()); ++o)
    for (const poly::Exponents& e : pattern.outputs[o]) used[e].push_back({o, term++});

  nodes_.push_back(MonomialNode{}); // root: the constant 1
  std::map<poly::Exponents, int, ExponentsLess> index{{poly::Exponents{}, 0}};

  // Lower degrees first, so every used divisor of a monomial exists when it is placed.
  std::vector<poly::Exponents> order;
  for (const auto& [e, uses] : used) order.push_back(e);
  std::stable_sort(order.begin(), order.end(), [n](const auto& a, const auto& b) { return graded_less(a, b, n); });

  // Recursively place e; its parent is a used divisor when one exists, else an intermediate.
  auto place = [&](auto&& self, const poly::Exponents& e) -> int {
    if (auto it = index.find(e); it != index.end()) return it->second;
    int parent = -1, variable = -1;
    for (int v = 0; v < n && parent < 0; ++v) {
      if (e[v] == 0) continue;
      poly::Exponents p = e;
      --p[v];
      if (auto it = index.find(p); it != index.end()) parent = it->second, variable = v;
    }
    if (parent < 0) { // no divisor placed yet: divide by the last variable and place that
      for (int v = n - 1; v >= 0; --v)
        if (e[v] > 0) {
          poly::Exponents p = e;
          --p[v];
          parent = self(self, p);
          variable = v;
          break;
        }
    }
    MonomialNode node;
    node.exponents = e;
    node.degree = total_degree(e, n);
    node.parent = parent;
    node.variable = variable;
    int id = static_cast<int>(nodes_.size());
    nodes_.push_back(std::move(node));
    nodes_[parent].children.push_back(id);
    index.emplace(e, id);
    return id;
  };
  for (const poly::Exponents& e : order) {
    int id = place(place, e);
    nodes_[id].uses = used[e];
  }
  if (auto it = used.find(poly::Exponents{}); it != used.end()) nodes_[0].uses = it->second;

  // Children by variable, then depth first with an explicit stack (pre-order).
  for (MonomialNode& node : nodes_)
    std::sort(node.children.begin(), node.children.end(),
              [this](int a, int b) { return nodes_[a].variable < nodes_[b].variable; });
  std::vector<int> stack{0};
  while (!stack.empty()) {
    int id = stack.back();
    stack.pop_back();
    dfs_.push_back(id);
    const auto& children = nodes_[id].children;
    for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back(*it);
  }
}

std::size_t MonomialTree::multiplies() const {
  std::size_t m = 0;
  for (const MonomialNode& node : nodes_) m += node.degree >= 2;
  return m;
}

} // namespace polyc::codegen
