// Named coatings and the coat-every-air-glass-surface scene option (coatings.h).
#include "frontend/coatings.h"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace polyc {

Coating quarter_wave_coating(double design_nm, double index) {
  Coating c;
  c.present = true;
  c.index = index;
  c.design_wavelength_nm = design_nm;
  return c;
}

Coating multi_layer_coating(double design_nm, double glass_nd) {
  Coating c; // index and design_wavelength_nm stay at their defaults: a stack is its layers
  c.present = true;
  const double n3 = std::clamp(1.38 * std::sqrt(glass_nd), 1.38, 2.05);
  c.layers = {{1.38, design_nm / (4 * 1.38)}, {2.05, design_nm / (2 * 2.05)}, {n3, design_nm / (4 * n3)}};
  return c;
}

double coating_substrate_nd(const LensSystem& lens, int i) {
  const Medium &before = lens.medium_before(i), &after = lens.surfaces[std::size_t(i)].medium;
  if (before.is_air() == after.is_air()) return 1.52;
  return before.is_air() ? after.nd() : before.nd();
}

std::optional<Coating> parse_coating_spec(std::string_view spec, std::string* error) {
  const std::string_view name = spec.substr(0, spec.find('@'));
  double design = 550.0;
  if (name.size() < spec.size()) {
    std::string_view w = spec.substr(name.size() + 1);
    double scale = 1;
    if (w.ends_with("nm")) w.remove_suffix(2);
    else if (w.ends_with("um")) w.remove_suffix(2), scale = 1000;
    const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), design);
    if (ec != std::errc{} || end != w.data() + w.size() || !(design * scale >= 100) || !(design * scale <= 20000)) {
      if (error)
        *error = "coating `" + std::string(spec) +
                 "`: the design wavelength after @ must be 100 to 20000 nm (550nm, 0.55um)";
      return std::nullopt;
    }
    design *= scale;
  }
  if (name == "none") return Coating{};
  if (name == "quarter_wave") return quarter_wave_coating(design);
  if (name == "multi") return multi_layer_coating(design);
  if (error)
    *error = "unknown coating `" + std::string(spec) + "`: expected none, quarter_wave or multi, optionally @550nm";
  return std::nullopt;
}

int coat_air_glass_surfaces(LensSystem& lens, const Coating& coating) {
  int coated = 0;
  for (std::size_t i = 0; i < lens.surfaces.size(); ++i) {
    Surface& s = lens.surfaces[i];
    if (s.coating.present || s.is_stop) continue;
    const bool before_air = lens.medium_before(int(i)).is_air(), after_air = s.medium.is_air();
    if (before_air == after_air) continue; // air–air (a stop, a flat) or cemented glass–glass
    // A named stack is fitted to this surface's glass (its last layer's index).
    s.coating = coating;
    if (coating.layers.size() == 3 && coating.layers[1].index == 2.05) {
      const double design = coating.layers[1].thickness_nm * 2 * 2.05;
      if (coating == multi_layer_coating(design))
        s.coating = multi_layer_coating(design, coating_substrate_nd(lens, int(i)));
    }
    ++coated;
  }
  return coated;
}

} // namespace polyc
