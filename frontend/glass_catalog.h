// The bundled glass catalogs (lenses/glass/*.csv, embedded at build time): SCHOTT 2017, OHARA,
// HOYA, HIKARI, SUMITA, CDGM. Lookup across makers, maker optional ("S-BAH11", "OHARA:S-BAH11"),
// ignoring case and punctuation (NSF57 = N-SF57 = n-sf57); the six-digit glass code for old names;
// the closest names for unknown ones.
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
  std::string maker;     // "SCHOTT", "OHARA", "HOYA", "HIKARI", "SUMITA", "CDGM"
  int code = 0;          // the maker's six-digit glass code (nd 1.517, Vd 64.2 → 517642)
  Dispersion dispersion; // Sellmeier or polynomial, with nd, vd and the valid wavelength range
};

// Parses one catalog table in the form of lenses/glass/*.csv: '#' comments, one header line, then
// a glass per row, in the Schott form (maker "SCHOTT": name,B1..B3,C1..C3,nd,Vd,lambda range) or
// the makers' form (name,formula 2|3,nd,Vd,code,lambda range,coefficients). Throws
// std::invalid_argument naming the row for a wrong field count, a bad number, an unsupported
// formula or values no glass has. The embedded catalogs are read with it at first use.
std::vector<Glass> parse_glass_table(std::string_view csv, std::string_view maker);

// The makers in the order a bare name is looked up (the first catalog that has it wins).
std::span<const std::string> glass_makers();
// The Schott 2017 catalog (158 glasses), the one polyc shipped alone before the others.
std::span<const Glass> glass_catalog();
// One maker's catalog (empty for an unknown maker); every catalog, in preference order.
std::span<const Glass> glass_catalog(std::string_view maker);
std::span<const Glass> all_glasses();

// "N-BK7", "n bk 7", "OHARA:S-BAH11", "ohara:sbah11": the maker is optional; without it the
// first maker in glass_makers() that lists the name wins.
std::optional<Glass> find_glass(std::string_view name);
// The spelling that finds exactly this glass: its bare name when that is the preferred
// glass of the name, else "MAKER:NAME".
std::string glass_reference(const Glass& g);
// Up to `max` names nearest to `name` (edit distance on the normalized spelling), spelled as
// glass_reference does; with a maker prefix only that maker's glasses.
std::vector<std::string> suggest_glasses(std::string_view name, int max = 3);
// "unknown glass 'X' (did you mean A, B?)", or "unknown glass maker 'M' in 'M:X' (the makers
// are SCHOTT, OHARA, ...)": the start of every unknown-glass message.
std::string unknown_glass_message(std::string_view name);
// "NSF57" for "N-SF57": upper case, letters and digits only.
std::string normalize_glass_name(std::string_view name);

// The six-digit code of nd/Vd (1.5168/64.17 → 517642), or 0 when they are not a glass's.
int glass_code(double nd, double vd);
// The catalog glass nearest to nd/Vd by glass code (of the glasses' own nd/Vd, not the makers'
// labels), for an old name no catalog lists: within
// ±1 in the nd digits (±0.001) and ±5 in the Vd digits (±0.5); ties go to the closest name
// (BK7 → N-BK7), then to the maker order. nullopt when no glass is that close.
std::optional<Glass> match_glass_code(double nd, double vd, std::string_view old_name);

} // namespace polyc::frontend
