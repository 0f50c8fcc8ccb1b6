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
// A broadband three-layer stack designed at `design_nm` for a glass of index `glass_nd`
// (quarter–half–quarter, air side first): MgF2 1.38 λ/4, ZrO2 2.05 λ/2, and a λ/4 layer of
// index 1.38 √n_glass (clamped to [1.38, 2.05]), which makes the reflectance vanish at the design
// wavelength (n₁² n_glass = n₃²); physical thickness λ / (4 n), λ / (2 n). Over 420–680 nm it
// reflects about 0.3 % on average against 0.5–1.4 % for the single MgF2 layer.
Coating multi_layer_coating(double design_nm = 550.0, double glass_nd = 1.52);
// The glass's index (nd) at surface i: the non-air side (1.52 when both sides are glass or air).
double coating_substrate_nd(const LensSystem& lens, int i);

// "none", "quarter_wave", "multi" (the stack for 1.52 glass; coat_air_glass_surfaces fits it
// to each surface's glass), optionally "@WAVELENGTH" with nm or um ("quarter_wave@550nm").
// nullopt and a message in `error` when the text is none of these.
std::optional<Coating> parse_coating_spec(std::string_view spec, std::string* error);

// Gives `coating` to every surface between air and a glass (either order) that has no coating
// of its own; returns how many surfaces it coated.
int coat_air_glass_surfaces(LensSystem& lens, const Coating& coating);

} // namespace polyc
