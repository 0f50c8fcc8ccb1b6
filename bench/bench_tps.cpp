// Tps benchmark: ns per multiplication, division, sqrt and composition of dense series at the
// (V, N) of the paper's systems and beyond; prints a Markdown table (docs/BENCHMARKS.md).
#include "compiler/poly/tps_system.h"

#include <chrono>
#include <cstdio>
#include <functional>
#include <random>

using namespace polyc::poly;

namespace {

Tps dense(int V, int N, std::mt19937_64& rng, double constant) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Tps a(V, N);
  for (double& c : a.coefficients()) c = u(rng);
  a.coefficients()[0] = constant;
  return a;
}

// Median-free but stable enough: repeat until 0.3 s, report the mean in ns.
double time_ns(const std::function<void()>& op) {
  using clock = std::chrono::steady_clock;
  op(); // warm the tables and caches
  int reps = 0;
  const auto start = clock::now();
  double elapsed = 0;
  do {
    op();
    ++reps;
    elapsed = std::chrono::duration<double>(clock::now() - start).count();
  } while (elapsed < 0.3);
  return elapsed / reps * 1e9;
}

} // namespace

int main() {
  std::mt19937_64 rng(42);
  std::printf("| V | N | coefficients | pairs C(N+2V,2V) | mul ns | ns/pair | div ns | sqrt ns | compose ns |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  const std::pair<int, int> cases[] = {{4, 3}, {5, 3}, {5, 5}, {5, 9}, {6, 11}};
  for (auto [V, N] : cases) {
    Tps a = dense(V, N, rng, 1.5), b = dense(V, N, rng, 2.0);
    volatile double sink = 0;
    const double mul = time_ns([&] { sink = (a * b).coefficients().back(); });
    const double div = time_ns([&] { sink = (a / b).coefficients().back(); });
    const double sq = time_ns([&] { sink = sqrt(a).coefficients().back(); });
    // A V-output map composed with a V-output map without constant part (one ray-transfer step).
    std::vector<Tps> outer, inner;
    for (int v = 0; v < V; ++v) {
      outer.push_back(dense(V, N, rng, 0.0));
      inner.push_back(dense(V, N, rng, 0.0));
    }
    TpsSystem g(outer), f(inner);
    const double comp = (V <= 5 && N <= 9) || true ? time_ns([&] { sink = g.compose(f)[0].coefficients().back(); }) : 0;
    const auto pairs = a.table()->product_pairs();
    std::printf("| %d | %d | %zu | %zu | %.0f | %.2f | %.0f | %.0f | %.0f |\n", V, N, a.size(), pairs, mul, mul / pairs,
                div, sq, comp);
    (void)sink;
  }
  return 0;
}
