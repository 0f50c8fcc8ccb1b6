// Building the per-output Horner tries: the variable order (greedy, fewest nodes), the tries, and
// the walk's units.
#include "compiler/codegen/horner_forest.h"

#include "compiler/codegen/kernel_plan.h"

#include <algorithm>
#include <cstdint>
#include <set>
#include <unordered_map>
#include <unordered_set>

namespace polyc::codegen {

namespace {

std::uint64_t key_of(const poly::Exponents& e) {
  std::uint64_t k = 0;
  for (int v = 0; v < poly::kMaxVariables; ++v) k |= static_cast<std::uint64_t>(e[v]) << (8 * v);
  return k;
}

// Calls `visit(prefix, variable)` for the prefixes of e of degree >= 1 when its variables are
// taken in `order` (the path from the root to e's node).
template <class Visit> void for_each_prefix(const poly::Exponents& e, const std::vector<int>& order, Visit visit) {
  poly::Exponents p{};
  for (int v : order)
    for (int k = 0; k < e[v]; ++k) {
      ++p[v];
      visit(p, v);
    }
}

// Nodes of an output's trie under `order`: what a node costs is one multiply-add.
std::size_t trie_nodes(const std::vector<poly::Exponents>& output, const std::vector<int>& order) {
  std::unordered_set<std::uint64_t> seen;
  for (const poly::Exponents& e : output)
    for_each_prefix(e, order, [&](const poly::Exponents& p, int) { seen.insert(key_of(p)); });
  return seen.size();
}

// Greedy, per output: each position takes the input that, with the rest in index order after it,
// gives the fewest nodes. On the optics patterns (parity in x, dx and in y, dy) it puts a parity
// pair first and the free inputs (wavelength, zoom) innermost: 1335 nodes at image degree 5,
// against 1419 in index order and 1983 at worst (the best order per output: 1323).
std::vector<int> choose_order(const std::vector<poly::Exponents>& output, int num_inputs) {
  std::vector<int> chosen, rest;
  for (int v = 0; v < num_inputs; ++v) rest.push_back(v);
  while (!rest.empty()) {
    std::size_t best = 0, best_nodes = 0;
    for (std::size_t i = 0; i < rest.size(); ++i) {
      std::vector<int> order = chosen;
      order.push_back(rest[i]);
      for (std::size_t j = 0; j < rest.size(); ++j)
        if (j != i) order.push_back(rest[j]);
      const std::size_t nodes = trie_nodes(output, order);
      if (i == 0 || nodes < best_nodes) best = i, best_nodes = nodes;
    }
    chosen.push_back(rest[best]);
    rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(best));
  }
  return chosen;
}

} // namespace

HornerForest::HornerForest(const Pattern& pattern, int max_unit_nodes) {
  const int n = pattern.num_inputs;
  int term = 0;
  for (const auto& output : pattern.outputs) {
    orders_.push_back(choose_order(output, n));
    const std::vector<int>& order = orders_.back();
    const int root = static_cast<int>(nodes_.size());
    roots_.push_back(root);
    nodes_.push_back(HornerNode{});
    std::unordered_map<std::uint64_t, int> index{{key_of(poly::Exponents{}), root}};
    for (const poly::Exponents& e : output) {
      int parent = root;
      for_each_prefix(e, order, [&](const poly::Exponents& p, int v) {
        auto [it, fresh] = index.emplace(key_of(p), static_cast<int>(nodes_.size()));
        if (fresh) {
          HornerNode node;
          node.exponents = p;
          node.variable = v;
          nodes_.push_back(std::move(node));
          nodes_[static_cast<std::size_t>(parent)].children.push_back(it->second);
        }
        parent = it->second;
      });
      nodes_[static_cast<std::size_t>(parent)].term = term++;
    }
    std::vector<int> position(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) position[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])] = i;
    for (std::size_t id = static_cast<std::size_t>(root); id < nodes_.size(); ++id)
      std::sort(nodes_[id].children.begin(), nodes_[id].children.end(), [&](int a, int b) {
        return position[static_cast<std::size_t>(nodes_[static_cast<std::size_t>(a)].variable)] <
               position[static_cast<std::size_t>(nodes_[static_cast<std::size_t>(b)].variable)];
      });
  }
  // A prefix without a term of its own (parity: x^2 on the way to x^3 in an x-like output) costs a
  // multiply and a multiply-add for no coefficient; skipped, its children hang from its parent
  // through the product of the two inputs, formed once per chunk. The image path of degree 5:
  // 1335 -> 1119 operations (the tessar's 4-input camera path at degree 7: 1801 -> 1057).
  for (HornerNode& node : nodes_) {
    std::vector<int> kept;
    for (int c : node.children) {
      HornerNode& child = nodes_[static_cast<std::size_t>(c)];
      bool skip = child.term < 0 && !child.children.empty() && child.variable2 < 0;
      for (int g : child.children) skip = skip && nodes_[static_cast<std::size_t>(g)].variable2 < 0;
      if (!skip) {
        kept.push_back(c);
        continue;
      }
      for (int g : child.children) {
        nodes_[static_cast<std::size_t>(g)].variable2 = child.variable;
        kept.push_back(g);
      }
      child.children.clear(); // no longer in any trie
    }
    node.children = std::move(kept);
  }
  // Subtree sizes: children are created after their parents, so a reverse sweep sees them first.
  for (std::size_t i = nodes_.size(); i-- > 0;)
    for (int c : nodes_[i].children) nodes_[i].size += nodes_[static_cast<std::size_t>(c)].size;

  const int limit = std::max(1, max_unit_nodes);
  auto make_units = [&](auto&& self, int output, int id) -> void {
    const HornerNode& node = nodes_[static_cast<std::size_t>(id)];
    if (node.size <= limit) {
      units_.push_back({output, id, false});
      return;
    }
    if (node.term >= 0) units_.push_back({output, id, true});
    for (int c : node.children) self(self, output, c);
  };
  for (int o = 0; o < static_cast<int>(roots_.size()); ++o)
    for (int c : nodes_[static_cast<std::size_t>(roots_[static_cast<std::size_t>(o)])].children)
      make_units(make_units, o, c);
}

std::size_t HornerForest::unit_operations(const HornerUnit& u) const {
  const HornerNode& node = nodes_[static_cast<std::size_t>(u.node)];
  int degree = 0;
  for (int v = 0; v < poly::kMaxVariables; ++v) degree += node.exponents[v];
  // The monomial's products beyond its inputs; hung through a skipped prefix, its last product is
  // one of pair_products(), counted there.
  const int products = std::max(0, degree - 1 - (node.variable2 >= 0 ? 1 : 0));
  return static_cast<std::size_t>((u.own_term_only ? 1 : node.size) + products);
}

std::size_t HornerForest::operations() const {
  std::size_t ops = pair_products().size();
  for (const HornerUnit& u : units_) ops += unit_operations(u);
  return ops;
}

std::size_t HornerForest::multiplies() const {
  std::size_t muls = pair_products().size();
  auto count = [&](auto&& self, int id) -> void {
    const HornerNode& node = nodes_[static_cast<std::size_t>(id)];
    if (node.term < 0 && !node.children.empty()) ++muls; // its first child's fold
    for (int c : node.children) self(self, c);
  };
  for (const HornerUnit& u : units_) {
    muls += unit_operations({u.output, u.node, true}) - 1; // the monomial's products
    if (!u.own_term_only) count(count, u.node);
  }
  return muls;
}

poly::Exponents HornerForest::pair_exponents(const HornerNode& node) {
  poly::Exponents e{};
  ++e[static_cast<std::size_t>(node.variable)];
  ++e[static_cast<std::size_t>(node.variable2)];
  return e;
}

std::vector<HornerForest::PairProduct> HornerForest::pair_products() const {
  std::set<std::pair<int, int>> pairs;
  for (const HornerNode& node : nodes_)
    if (node.variable2 >= 0)
      pairs.insert({std::min(node.variable, node.variable2), std::max(node.variable, node.variable2)});
  std::vector<PairProduct> products;
  for (const auto& [first, second] : pairs) {
    PairProduct p{first, second, {}};
    ++p.exponents[static_cast<std::size_t>(first)];
    ++p.exponents[static_cast<std::size_t>(second)];
    products.push_back(p);
  }
  return products;
}

} // namespace polyc::codegen
