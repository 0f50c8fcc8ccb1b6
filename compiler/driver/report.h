// The text dumps of a compilation: the setup (--print-after=setup), the paths (`polyc emit
// --emit=paths`, every path with its events) and the term statistics (`polyc stats LENS`: paths
// of each kind, term counts per path, output and degree, totals).
#pragma once

#include "compiler/driver/driver.h"

#include <string>
#include <vector>

namespace polyc::driver {

std::string format_setup(const Compilation& c);
std::string format_paths(const Compilation& c);

// per_path = false prints only the counts and the totals. A term counts when
// |c| > rel_tolerance · max |c| of its output (0: every stored term).
std::string format_stats(const Compilation& c, bool per_path = true, double rel_tolerance = 0.0);

// counts[d] = terms of total degree d in `output` (d = 0..degree) above the relative tolerance.
std::vector<int> terms_per_degree(const poly::Output& output, int degree, double rel_tolerance = 0.0);

} // namespace polyc::driver
