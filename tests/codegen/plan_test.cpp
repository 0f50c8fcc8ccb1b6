// Kernel planning: grouping by sparsity pattern, unions, the shared monomial tree, validation.
#include "compiler/codegen/codegen.h"
#include "compiler/codegen/kernel_plan.h"
#include "synthetic_systems.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

using namespace polyc;
using namespace polyc::codegen;
using polyc::testing::SyntheticShape;

TEST_CASE("861 ghosts with one sparsity pattern share one kernel", "[codegen][plan]") {
  auto ghosts = testing::ghost_family(861, {5, 3, 9}, 42);
  ModulePlan plan = plan_module(ghosts, false, 0.25);
  REQUIRE(plan.kernels.size() == 1);
  CHECK(plan.kernels[0].paths.size() == 861);
  CHECK(plan.kernels[0].pattern.num_terms() == 144);
  // Each table: 2 normalization entries per input, then the 144 coefficients.
  CHECK(plan.paths[100].table.size() == 2 * 5 + 144);
  CHECK(plan.paths[100].table[0] == Approx(1.0 / 12.5));
}

TEST_CASE("nearly equal patterns are merged into a union with zero coefficients", "[codegen][plan]") {
  auto ghosts = testing::ghost_family(200, {5, 3, 9}, 7, 0.3);
  ModulePlan exact = plan_module(ghosts, false, 0.0);
  ModulePlan merged = plan_module(ghosts, false, 0.25);
  CHECK(exact.kernels.size() > 10);
  CHECK(merged.kernels.size() == 1);
  // A pruned ghost reads zeros for the terms it lacks.
  for (std::size_t p = 0; p < ghosts.size(); ++p) {
    const PathPlan& pp = merged.paths[p];
    int zeros = 0;
    for (std::size_t i = 10; i < pp.table.size(); ++i) zeros += pp.table[i] == 0.0;
    CHECK(static_cast<int>(pp.table.size()) - 10 - zeros == pp.nonzero_terms);
  }
}

TEST_CASE("folded constants give one kernel per path", "[codegen][plan]") {
  auto ghosts = testing::ghost_family(20, {4, 3, 4}, 3);
  ModulePlan plan = plan_module(ghosts, true, 0.25);
  CHECK(plan.kernels.size() == 20);
  for (const KernelSpec& k : plan.kernels) CHECK(k.folded);
}

TEST_CASE("monomial tree: one multiply per monomial, each node its parent times one input", "[codegen][plan]") {
  for (int degree : {1, 3, 5, 7}) {
    SyntheticShape shape{5, degree, 9};
    auto s = testing::optics_system(shape, 11, "image");
    Pattern p = pattern_of(s);
    MonomialTree tree(p);
    std::set<poly::Exponents> used;
    for (const auto& out : p.outputs) used.insert(out.begin(), out.end());
    std::size_t uses = 0;
    for (const MonomialNode& node : tree.nodes()) {
      uses += node.uses.size();
      if (node.parent < 0) continue;
      poly::Exponents e = tree.nodes()[node.parent].exponents;
      ++e[node.variable];
      CHECK(e == node.exponents);
    }
    CHECK(uses == p.num_terms());
    CHECK(tree.depth_first().size() == tree.nodes().size());
    // Intermediates (products no term uses) stay rare with parents chosen among used monomials.
    CHECK(tree.monomials() <= used.size() + used.size() / 10 + 2);
    if (degree == 3) {
      CHECK(used.size() == 48);
      CHECK(tree.multiplies() <= 50);
    }
  }
}

// The most multiply-adds one output gets in any `window` consecutive operations (products and
// multiply-adds, in the order accumulate() emits them) of the walk `order`.
static int busiest_output(const MonomialTree& tree, const std::vector<int>& order, std::size_t window) {
  std::vector<int> ops; // the output of each multiply-add, -1 for a product
  for (int id : order) {
    const MonomialNode& node = tree.nodes()[id];
    if (id == 0) continue;
    if (node.degree >= 2) ops.push_back(-1);
    for (const MonomialNode::Use& use : node.uses) ops.push_back(use.output);
  }
  int busiest = 0;
  std::vector<int> count(16, 0);
  for (std::size_t k = 0; k < ops.size(); ++k) {
    if (ops[k] >= 0) busiest = std::max(busiest, ++count[ops[k]]);
    if (k >= window && ops[k - window] >= 0) --count[ops[k - window]];
  }
  return busiest;
}

TEST_CASE("emission order: parents first, no output's multiply-adds in runs", "[codegen][plan]") {
  for (int degree : {3, 5, 7}) {
    auto s = testing::optics_system({6, degree, 9}, 99, "image");
    MonomialTree tree(pattern_of(s));
    const std::vector<int>& order = tree.emission_order();
    REQUIRE(order.size() == tree.nodes().size());
    CHECK(order.front() == 0);
    std::vector<int> position(order.size(), -1);
    for (std::size_t k = 0; k < order.size(); ++k) {
      REQUIRE(position[order[k]] == -1); // each node once
      position[order[k]] = static_cast<int>(k);
    }
    for (std::size_t id = 1; id < tree.nodes().size(); ++id) CHECK(position[tree.nodes()[id].parent] < position[id]);
    if (degree == 3) continue; // about 270 operations: little more than one window
    // One accumulator per output, latency 4, 2 pipes: an output takes at most one multiply-add per
    // 8 operations. Depth first, the transmittance's even monomials come in runs that exceed it
    // (65 of 500 at degree 5, 68 at degree 7); merged by output set they stay below.
    INFO("degree " << degree);
    CHECK(busiest_output(tree, tree.depth_first(), 500) > 500 / 8);
    CHECK(busiest_output(tree, order, 500) <= 500 / 8);
  }
}

TEST_CASE("graded order matches compiler/poly: degree, then first variable most significant", "[codegen][plan]") {
  poly::Exponents x2{2}, xy{1, 1}, y2{0, 2}, x{1};
  CHECK(graded_less(x, x2, 2));
  CHECK(graded_less(x2, xy, 2));
  CHECK(graded_less(xy, y2, 2));
  CHECK_FALSE(graded_less(y2, xy, 2));
}

TEST_CASE("systems the back end cannot compile are rejected with the path named", "[codegen][plan]") {
  auto s = testing::optics_system({4, 2, 4}, 1, "ghost_2_5");
  auto expect_error = [](std::vector<poly::PolySystem> v, const std::string& part) {
    try {
      plan_module(v, false, 0.25);
      FAIL("no error");
    } catch (const CodegenError& e) {
      CHECK_THAT(e.what(), Catch::Contains(part));
    }
  };
  auto bad = s;
  bad.outputs[1].terms[0].coefficient = std::numeric_limits<double>::quiet_NaN();
  expect_error({bad}, "ghost_2_5");
  bad = s;
  bad.inputs[2].scale = 0;
  expect_error({bad}, "scale must be finite and nonzero");
  bad = s;
  bad.outputs[0].terms[0].exponents[6] = 1;
  expect_error({bad}, "variable 6");
  expect_error({s, s}, "two paths are called 'ghost_2_5'");
  expect_error({}, "nothing to compile");
  bad = s;
  bad.inputs.clear();
  expect_error({bad}, "has 0 inputs");
}

TEST_CASE("FLOPs per ray count normalization, products and multiply-adds", "[codegen][plan]") {
  auto ghosts = testing::ghost_family(1, {5, 3, 9}, 5);
  ModulePlan plan = plan_module(ghosts, false, 0.25);
  KernelSpec& k = plan.kernels[0];
  k.accumulators = 1;
  std::size_t constant_terms = k.tree.nodes()[0].uses.size();
  CHECK(flops_per_ray(k) == 2 * 5 + k.tree.multiplies() + 2 * (144 - constant_terms));
}

TEST_CASE("Horner forest: one trie per output, every term a node, a multiply-add per node", "[codegen][plan][horner]") {
  for (int degree : {3, 5, 7}) {
    INFO("image path, degree " << degree);
    auto systems = std::vector{testing::optics_system({6, degree, 9}, 99, "image")};
    ModulePlan plan = plan_module(systems, false, 0.25);
    const Pattern& pattern = plan.kernels[0].pattern;
    const HornerForest forest(pattern, 1 << 30);
    REQUIRE(forest.roots().size() == 9);
    // Every term is exactly one node of its output's trie, each node its parent times one input.
    std::set<int> terms;
    for (std::size_t o = 0; o < 9; ++o) {
      std::vector<int> stack{forest.roots()[o]};
      while (!stack.empty()) {
        const HornerNode& node = forest.nodes()[static_cast<std::size_t>(stack.back())];
        stack.pop_back();
        if (node.term >= 0) CHECK(terms.insert(node.term).second);
        if (node.children.empty()) CHECK(node.term >= 0); // no leaf without a coefficient
        for (int c : node.children) {
          const HornerNode& child = forest.nodes()[static_cast<std::size_t>(c)];
          poly::Exponents e = child.exponents;
          --e[static_cast<std::size_t>(child.variable)];
          if (child.variable2 >= 0) { // through a skipped prefix, which has no term of its own
            --e[static_cast<std::size_t>(child.variable2)];
            poly::Exponents skipped = node.exponents;
            ++skipped[static_cast<std::size_t>(child.variable2)];
            CHECK(std::find(pattern.outputs[o].begin(), pattern.outputs[o].end(), skipped) == pattern.outputs[o].end());
          }
          CHECK(e == node.exponents);
          stack.push_back(c);
        }
      }
    }
    CHECK(terms.size() == pattern.num_terms());
    // Unsplit, the units are the roots' children and the walk costs one operation per node: 267,
    // 1335 and 4631 trie nodes besides the roots, of which the prefixes without a term are
    // skipped (the monomial walk does 269, 1449 and 5301).
    const std::size_t want[] = {221, 1119, 4021};
    CHECK(forest.operations() == want[(degree - 3) / 2]);
    CHECK(forest.operations() <= plan.kernels[0].tree.multiplies() + pattern.num_terms());
    // The free inputs (wavelength 4, zoom 5) innermost in every output's order.
    for (std::size_t o = 0; o < 9; ++o) {
      const auto& order = forest.variable_order(o);
      CHECK(std::set<int>(order.end() - 2, order.end()) == std::set<int>{4, 5});
    }
    // Split into subtrees of at most 5 nodes: the same terms, plus the split units' products.
    const HornerForest split(pattern, 5);
    CHECK(split.units().size() > forest.units().size());
    std::size_t own = 0;
    for (const HornerUnit& u : split.units()) {
      own += u.own_term_only;
      if (!u.own_term_only) CHECK(split.nodes()[static_cast<std::size_t>(u.node)].size <= 5);
    }
    CHECK(own > 0);
    CHECK(split.operations() > forest.operations());
  }
}

TEST_CASE("Horner FLOPs count a multiply-add per node and plain multiplies once", "[codegen][plan][horner]") {
  auto systems = std::vector{testing::optics_system({6, 5, 9}, 99, "image")};
  ModulePlan plan = plan_module(systems, false, 0.25);
  KernelSpec& k = plan.kernels[0];
  k.walk = Walk::horner;
  k.horner = HornerForest(k.pattern, 1 << 30);
  k.accumulators = 1;
  CHECK(flops_per_ray(k) == 2 * 6 + 2 * k.horner.operations() - k.horner.multiplies());
  CHECK(k.horner.multiplies() > 0); // prefixes without a term of their own (parity)
  CHECK_THAT(to_text(plan), Catch::Contains("Horner: 1119 operations ("));
}

namespace {
// The lines of `text` that start with `prefix`.
std::vector<std::string> lines_starting(const std::string& text, const std::string& prefix) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    if (line.rfind(prefix, 0) == 0) out.push_back(line);
    pos = end + 1;
  }
  return out;
}
} // namespace

TEST_CASE("the plan prints one line per kernel and one per path", "[codegen][plan][print]") {
  // Two families of different shape: they cannot share a kernel.
  auto ghosts = testing::ghost_family(3, {5, 3, 9}, 42);
  ghosts.push_back(testing::optics_system({4, 3, 4}, 1, "image"));
  ModulePlan plan = plan_module(ghosts, false, 0.25);
  REQUIRE(plan.kernels.size() == 2);
  const std::string text = to_text(plan);
  INFO(text);
  CHECK(text.rfind("; module plan: 2 kernels, 4 paths\n", 0) == 0);
  const auto kernels = lines_starting(text, "kernel ");
  REQUIRE(kernels.size() == 2);
  CHECK_THAT(kernels[0], Catch::StartsWith("kernel k0 shared: 5 inputs, 9 outputs, degree 3, 144 terms ["));
  CHECK_THAT(kernels[0], Catch::EndsWith(", 3 paths"));
  CHECK_THAT(kernels[0], Catch::Contains(std::to_string(flops_per_ray(plan.kernels[0])) + " FLOPs/ray"));
  CHECK_THAT(kernels[0], Catch::Contains(std::to_string(plan.kernels[0].tree.monomials()) + " monomials"));
  CHECK_THAT(kernels[1], Catch::StartsWith("kernel k1 shared: 4 inputs, 4 outputs, degree 3, "));
  CHECK_THAT(kernels[1], Catch::EndsWith(", 1 path"));
  // Terms per output add up to the pattern's terms.
  const std::size_t open = kernels[1].find('['), close = kernels[1].find(']');
  std::istringstream per_output(kernels[1].substr(open + 1, close - open - 1));
  std::size_t sum = 0, outputs = 0;
  for (std::size_t n; per_output >> n; ++outputs) sum += n;
  CHECK(outputs == 4);
  CHECK(sum == plan.kernels[1].pattern.num_terms());
  // Path name → kernel, with its nonzero terms out of the kernel's.
  const auto paths = lines_starting(text, "path ");
  REQUIRE(paths.size() == 4);
  CHECK(paths[0] == "path 0 '" + ghosts[0].name + "' -> k0: 144 of 144 terms");
  CHECK(paths[3] == "path 3 'image' -> k1: " + std::to_string(plan.paths[3].nonzero_terms) + " of " +
                        std::to_string(plan.kernels[1].pattern.num_terms()) + " terms");
  // Deterministic: the same systems print the same plan.
  CHECK(to_text(plan_module(ghosts, false, 0.25)) == text);
}

TEST_CASE("a folded plan prints one folded kernel per path", "[codegen][plan][print]") {
  auto ghosts = testing::ghost_family(20, {4, 3, 4}, 3);
  const std::string text = to_text(plan_module(ghosts, true, 0.25));
  const auto kernels = lines_starting(text, "kernel ");
  CHECK(kernels.size() == 20);
  for (const std::string& k : kernels) {
    CHECK_THAT(k, Catch::Contains(" folded: 4 inputs, 4 outputs, degree 3"));
    CHECK_THAT(k, Catch::EndsWith(", 1 path"));
  }
  const auto paths = lines_starting(text, "path ");
  REQUIRE(paths.size() == 20);
  CHECK_THAT(paths[7], Catch::StartsWith("path 7 '" + ghosts[7].name + "' -> k7: "));
}

TEST_CASE("a merged plan prints the paths that read zeros for missing terms", "[codegen][plan][print]") {
  auto ghosts = testing::ghost_family(200, {5, 3, 9}, 7, 0.3);
  ModulePlan plan = plan_module(ghosts, false, 0.25);
  REQUIRE(plan.kernels.size() == 1);
  const std::string total = std::to_string(plan.kernels[0].pattern.num_terms());
  const auto paths = lines_starting(to_text(plan), "path ");
  REQUIRE(paths.size() == 200);
  int pruned_lines = 0, pruned_plans = 0;
  for (std::size_t p = 0; p < paths.size(); ++p) {
    CHECK_THAT(paths[p],
               Catch::EndsWith("-> k0: " + std::to_string(plan.paths[p].nonzero_terms) + " of " + total + " terms"));
    pruned_lines += !Catch::EndsWith(" " + total + " of " + total + " terms").match(paths[p]);
    pruned_plans += std::to_string(plan.paths[p].nonzero_terms) != total;
  }
  CHECK(pruned_lines == pruned_plans);
  CHECK(pruned_plans > 20); // about 30% of the family lost terms
}
