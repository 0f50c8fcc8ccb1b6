// The front half of `polyc compile` for a lens file: parse → paths → expansion → passes, with
// the stage times, and optionally the configuration chosen for an error bound (--max-error).
#pragma once
#include "compiler/poly/poly_system.h"

#include <string>
#include <vector>

namespace polyc::cli {

struct LensStages {
  double parse = 0, paths = 0, expansion = 0, passes = 0, measure = 0;
};

// --max-error: per path the lowest degree (up to the requested one) within max_error_mm of the
// exact trace on `rays` plausible rays over `domain` of the normalized input domain.
struct ErrorBound {
  double max_error_mm = -1; // < 0: no bound, the scene's degree everywhere
  int rays = 256;
  double domain = 1.0;
};

struct LensSystems {
  std::vector<poly::PolySystem> systems;
  bool use_double = false; // the bound needs double precision
  std::string report;      // what was chosen (empty without a bound)
};

// degree < 0: the scene's (with a bound: 9). Throws std::runtime_error with the diagnostics.
LensSystems build_systems(const std::string& lens_file, int degree, const ErrorBound& bound, LensStages& times);

// "1um", "0.5 mm", "200nm" → mm; throws std::invalid_argument naming the accepted units.
double parse_length_mm(const std::string& text);

} // namespace polyc::cli
