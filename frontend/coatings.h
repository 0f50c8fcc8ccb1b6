// Named anti-reflection coatings (the DSL's `coating quarter_wave` / `coating multi` and
// polyflare's --coating), and coating every air–glass surface of a lens that has none.
#pragma once
#include "frontend/lens_system.h"

#include <optional>
#include <string>
#include <string_view>

namespace polyc {

// A single MgF2 quarter-wave layer at `design_nm`.
Coating quarter_wave_coating(double design_nm = 550.0, double index = 1.38);
// A broadband three-layer stack designed at `design_nm` (quarter–half–quarter, air side first):
// MgF2 1.38 λ/4, ZrO2 2.05 λ/2, Al2O3 1.63 λ/4 (physical thickness λ / (4 n), λ / (2 n)).
Coating multi_layer_coating(double design_nm = 550.0);

// "none", "quarter_wave", "multi", optionally "@WAVELENGTH" with nm or um ("quarter_wave@550nm").
// nullopt and a message in `error` when the text is none of these.
std::optional<Coating> parse_coating_spec(std::string_view spec, std::string* error);

// Gives `coating` to every surface between air and a glass (either order) that has no coating
// of its own; returns how many surfaces it coated.
int coat_air_glass_surfaces(LensSystem& lens, const Coating& coating);

} // namespace polyc
