// libFuzzer entry point for the glass catalogs: the table parser (frontend::parse_glass_table, the
// reader of the embedded lenses/glass/*.csv) and the lookups by name, MAKER:NAME and glass code.
// A table either parses or throws std::invalid_argument; every glass it yields has finite indices
// over its own wavelength range or says where not; lookups never crash, whatever the text.
#include "frontend/glass_catalog.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

using namespace polyc::frontend;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  // The table, in both forms (the Schott one is chosen by the maker name).
  for (std::string_view maker : {"SCHOTT", "OHARA"}) {
    try {
      for (const Glass& g : parse_glass_table(text, maker)) {
        if (g.name.empty() || g.maker != maker || g.code < 0 || g.code > 9999999) std::abort();
        const polyc::Dispersion& d = g.dispersion;
        if (!(d.lambda_min_nm > 0 && d.lambda_max_nm > d.lambda_min_nm)) std::abort();
        // n(λ) is computed (a pole of a nonsense Sellmeier term may make it inf or NaN: no crash).
        (void)polyc::refractive_index(d, 0.5 * (d.lambda_min_nm + d.lambda_max_nm));
      }
    } catch (const std::invalid_argument&) {}
  }
  // Lookups: the first line as a name (bare, or MAKER:NAME when it has a colon), as a lens file
  // gives one; 256 bytes are far more than any glass name.
  const std::string_view name = text.substr(0, std::min<std::size_t>(text.find('\n'), 256));
  if (auto g = find_glass(name)) {
    if (!find_glass(glass_reference(*g))) std::abort(); // the reference finds the glass again
  } else {
    (void)unknown_glass_message(name); // with the nearest names (suggest_glasses)
  }
  (void)normalize_glass_name(name);
  // nd and Vd from the first 16 bytes: any doubles, NaN and infinities included.
  if (size >= 16) {
    double nd = 0, vd = 0;
    std::memcpy(&nd, data, sizeof nd);
    std::memcpy(&vd, data + 8, sizeof vd);
    (void)glass_code(nd, vd);
    if (auto g = match_glass_code(nd, vd, text.substr(16, 256))) (void)glass_reference(*g);
  }
  return 0;
}
