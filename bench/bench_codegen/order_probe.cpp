// throwaway: dump the monomial tree in DFS order
#include "compiler/codegen/kernel_plan.h"
#include "synthetic_systems.h"
#include <cstdio>
#include <cstdlib>
using namespace polyc;
int main(int argc, char** argv) {
  int degree = argc > 1 ? std::atoi(argv[1]) : 5;
  std::vector<poly::PolySystem> one{testing::optics_system({6, degree, 9}, 99, "image")};
  codegen::ModulePlan plan = codegen::plan_module(one, false, 0.0);
  const auto& k = plan.kernels[0];
  const auto& nodes = k.tree.nodes();
  for (int id : (std::getenv("EMIT") ? k.tree.emission_order() : k.tree.depth_first())) {
    const auto& n = nodes[id];
    std::printf("%d %d %d %d", id, n.degree, n.parent, n.variable);
    for (auto u : n.uses) std::printf(" %d", u.output);
    std::printf("\n");
  }
}
