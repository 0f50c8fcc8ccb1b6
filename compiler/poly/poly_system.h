// PolySystem: the sparse, named polynomial system one light path compiles to — the contract
// between the paths stage (which builds it from Tps expansions) and the code generators.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace polyc::poly {

constexpr int kMaxVariables = 8;
constexpr int kMaxDegree = 15;

using Exponents = std::array<std::uint8_t, kMaxVariables>;

// An input variable: kernels take the physical value p and evaluate the polynomial in the
// normalized variable u = (p - offset) / scale, which keeps high-degree coefficients O(1).
struct Variable {
  std::string name; // "x", "y", "dx", "dy", "lambda", "zoom", ...
  double offset = 0.0;
  double scale = 1.0;
};

struct Term {
  Exponents exponents{}; // one per input, unused entries 0
  double coefficient = 0.0;
};

struct Output {
  std::string name;        // "x", "y", "dx", "dy", "stop1_x", "T", ...
  std::vector<Term> terms; // graded order (total degree, then the Tps monomial order)
};

// How well the system reproduces the exact tracer, measured on test rays drawn over the path's
// plausible domain (compiler/fit): the metadata every compiled path carries into its module.
struct Accuracy {
  std::string method = "taylor"; // how the coefficients were made: taylor | lsq | minimax
  double max_error = -1.0;       // sensor position |(dx, dy)| over the test rays, mm; < 0: not measured
  double rms_error = -1.0;       // the same, root mean square
  std::uint64_t rays = 0;        // test rays measured; 0: not measured

  bool measured() const { return rays > 0 && max_error >= 0.0; }
};

struct PolySystem {
  std::string name; // "image", "ghost_3_7", ...
  std::vector<Variable> inputs;
  std::vector<Output> outputs;
  int degree = 0; // truncation degree the system was built at
  Accuracy accuracy;

  int total_terms() const {
    int n = 0;
    for (const Output& o : outputs) n += static_cast<int>(o.terms.size());
    return n;
  }
};

// Reference evaluation: loop over the coefficients (the "interpreted" baseline that the
// generated code must agree with). `physical` has one value per input; writes one per output.
void evaluate(const PolySystem& system, const double* physical, double* out);

} // namespace polyc::poly
