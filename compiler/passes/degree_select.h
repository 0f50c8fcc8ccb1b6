// Per-path degree choice: the lowest Taylor degree that meets a criterion against the exact trace
// of the same path (lower degrees are truncations of the expansion built at the highest one: a
// lower-degree Taylor polynomial is a prefix of it). One DegreeChoice for every chooser: the
// position choosers here (--auto-degree, --max-error) and the flare's film-flux chooser.
#pragma once

#include "compiler/paths/expand.h"
#include "compiler/poly/poly_system.h"

#include <string>
#include <vector>

namespace polyc::passes {

// Sample rays: points of the normalized domain (pupil disk × direction disk, scaled by `scale`,
// λ and zoom spread over their range), as physical inputs. Deterministic (Halton points).
std::vector<std::vector<double>> sample_rays(const paths::ExpansionSetup& setup, int count, double scale);

struct DegreeChoice {
  std::string path;
  int degree = 0;            // the chosen degree
  bool met = false;          // false: no candidate degree meets the criterion
  int first_degree = 0;      // error[i] is the error of degree first_degree + i
  std::vector<double> error; // per candidate degree, in the chooser's measure
  double rounding_mm = 0;    // position choosers: max |float − double| at the chosen degree
  int rays = 0;              // sample rays the exact tracer carried
  double error_at(int degree) const { return error[std::size_t(degree - first_degree)]; }
};

// The sensor-position criterion: max |poly − exact| of (x, y) over the sample rays, in mm.
struct PositionCriterion {
  double tolerance_mm = 1e-3;
  int rays = 64;
  double domain = 1.0;         // share of the normalized domain sampled
  bool plausible_only = false; // only rays that pass every semi-aperture (else: vignetting ignored)
  bool float_rounding = false; // also measure float rounding at the chosen degree
};

// Per path (paths and systems parallel), errors of every degree 0..built and the lowest degree
// d >= 1 within the tolerance; the built degree when none is. A path that carries none of the
// sample rays has nothing to measure and contributes no light: it keeps degree 1.
std::vector<DegreeChoice> choose_degrees(const std::vector<paths::LightPath>& paths,
                                         const std::vector<poly::PolySystem>& systems,
                                         const paths::ExpansionSetup& setup, const PositionCriterion& criterion);

// Whether float evaluation would eat into `tolerance_mm`: its rounding added to the truncation
// error exceeds the bound, by more than a 10 % share of it.
bool needs_double(const std::vector<DegreeChoice>& choices, double tolerance_mm);

// The --auto-degree line: "degrees chosen: 3:12 5:4 (2 paths miss the tolerance even at degree 7)".
std::string describe_degrees(const std::vector<DegreeChoice>& choices, int built_degree);

// The --max-error report: degrees, precision, the worst path, the image path and every unmet one.
std::string describe_error_bound(const std::vector<DegreeChoice>& choices, double tolerance_mm, bool use_double);

} // namespace polyc::passes
