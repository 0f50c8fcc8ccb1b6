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
  emission_ = spread_by_outputs();
}

// One accumulator per output is a chain of multiply-adds of latency 4: on two FMA pipes an output
// can take one multiply-add per 8 operations. Depth first, the monomials come in runs that feed
// the same outputs (by parity: x-like ones feed 4 outputs, y-like 4, even ones only the
// transmittance), and some stretches give one output more than that (the transmittance 65-68
// multiply-adds in 500 operations in the image paths of degree 5 and 7), so its chain stalls the
// pipes. Here the used monomials are grouped by the set of outputs they feed, each group keeps its
// depth-first order, and the groups are merged in proportion to their sizes (the k-th of n due at
// (k + 1/2) / n of the walk); a monomial's ancestors that are not placed yet come just before it,
// with their own terms. Same order for every kernel form, so their float bits stay equal.
std::vector<int> MonomialTree::spread_by_outputs() const {
  std::map<std::vector<int>, int> group_of; // the outputs a monomial feeds -> its group
  std::vector<std::vector<int>> groups;
  for (int id : dfs_) {
    if (nodes_[id].uses.empty() || id == 0) continue;
    std::vector<int> outputs;
    for (const MonomialNode::Use& use : nodes_[id].uses) outputs.push_back(use.output);
    std::sort(outputs.begin(), outputs.end());
    outputs.erase(std::unique(outputs.begin(), outputs.end()), outputs.end());
    auto [it, fresh] = group_of.emplace(std::move(outputs), static_cast<int>(groups.size()));
    if (fresh) groups.emplace_back();
    groups[it->second].push_back(id);
  }
  std::vector<int> order{0};
  std::vector<char> placed(nodes_.size(), 0);
  placed[0] = 1;
  // Ancestors first: a product needs its parent (a used ancestor comes with its terms, early).
  auto place = [&](auto&& self, int id) -> void {
    if (placed[id]) return;
    self(self, nodes_[id].parent);
    placed[id] = 1;
    order.push_back(id);
  };
  std::vector<std::size_t> next(groups.size(), 0);
  for (;;) {
    int pick = -1;
    double due = 0;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      if (next[g] == groups[g].size()) continue;
      const double d = (static_cast<double>(next[g]) + 0.5) / static_cast<double>(groups[g].size());
      if (pick < 0 || d < due) pick = static_cast<int>(g), due = d;
    }
    if (pick < 0) break;
    place(place, groups[pick][next[pick]++]);
  }
  for (int id : dfs_) place(place, id); // intermediates below which nothing is used (none today)
  return order;
}

std::size_t MonomialTree::multiplies() const {
  std::size_t m = 0;
  for (const MonomialNode& node : nodes_) m += node.degree >= 2;
  return m;
}

} // namespace polyc::codegen
