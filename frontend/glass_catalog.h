// The bundled Schott glass catalog (lenses/glass/schott-2017.csv, embedded at build time):
// lookup that ignores case and punctuation (NSF57 = N-SF57 = n-sf57) and suggests the
// closest names for unknown ones.
#pragma once

#include "frontend/dispersion.h"

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace polyc::frontend {

struct Glass {
  std::string name;      // canonical spelling, e.g. "N-SF57"
  Dispersion dispersion; // Sellmeier, with nd, vd and the valid wavelength range
};

std::span<const Glass> glass_catalog();
std::optional<Glass> find_glass(std::string_view name);
// Up to `max` catalog names nearest to `name` (edit distance on the normalized spelling).
std::vector<std::string> suggest_glasses(std::string_view name, int max = 3);
// "NSF57" for "N-SF57": upper case, letters and digits only.
std::string normalize_glass_name(std::string_view name);

} // namespace polyc::frontend
