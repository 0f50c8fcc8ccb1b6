// The DSL printer: LensFile → .lens text. Plain output reads back to the same LensFile;
// normalized output (the --emit=lens dump) spells out every default and adds derived data
// (vertex z, index at d) as comments, so a golden test shows any change of meaning.
#include "frontend/print.h"

#include "frontend/glass_catalog.h"
#include "frontend/paraxial.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace polyc::frontend {
namespace {

bool is_identifier(std::string_view s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == ':')) return false;
  return true;
}

std::string string_literal(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n' || c == '\r' || c == '\t') {
      out += ' ';
      continue;
    }
    out += c;
  }
  return out + "\"";
}

// A medium label: bare when it reads back as one identifier that is not a keyword.
std::string label(std::string_view s) {
  static const char* kReserved[] = {"air", "index", "sellmeier"};
  bool reserved = std::any_of(std::begin(kReserved), std::end(kReserved), [&](const char* k) { return s == k; });
  return is_identifier(s) && !reserved ? std::string(s) : string_literal(s);
}

std::string medium_text(const Medium& m) {
  const Dispersion& d = m.dispersion;
  if (m.is_air() && m.name == "air") return "air";
  // A catalog glass by the spelling that finds it again: bare, or MAKER:NAME where the bare name
  // is another maker's glass.
  if (m.catalog) return label(m.maker.empty() ? m.name : glass_reference(Glass{m.name, m.maker, 0, {}}));
  std::string prefix = m.name.empty() ? "" : label(m.name) + " ";
  switch (d.model) {
  case Dispersion::Model::Abbe: return prefix + format_number(d.nd) + "/" + format_number(d.vd);
  case Dispersion::Model::Sellmeier:
    return prefix + "sellmeier B " + format_number(d.B[0]) + " " + format_number(d.B[1]) + " " + format_number(d.B[2]) +
           " C " + format_number(d.C[0]) + " " + format_number(d.C[1]) + " " + format_number(d.C[2]);
  case Dispersion::Model::Constant: return prefix + "index " + format_number(d.n_const);
  case Dispersion::Model::Polynomial: return label(m.name); // only catalog glasses have it
  }
  return "air";
}

std::string thickness_text(const LensSystem& lens, const Surface& s) {
  if (s.thickness.size() == 1) return format_number(s.thickness[0]);
  std::string out = "[";
  for (size_t i = 0; i < s.thickness.size(); ++i) {
    if (i) out += ", ";
    if (i < lens.zoom_positions.size()) out += lens.zoom_positions[i] + " ";
    out += format_number(s.thickness[i]);
  }
  return out + "]";
}

std::string shape_text(const Surface& s, bool normalized) {
  switch (s.shape) {
  case SurfaceShape::Flat: return "flat";
  case SurfaceShape::Spherical: return "radius " + format_number(s.radius);
  case SurfaceShape::CylinderX: return "radius " + format_number(s.radius) + " cylinder x";
  case SurfaceShape::CylinderY: return "radius " + format_number(s.radius) + " cylinder y";
  case SurfaceShape::Asphere: {
    std::string out = s.radius == 0 ? std::string("flat") : "radius " + format_number(s.radius);
    out += " conic " + format_number(s.asphere.conic);
    static const char* kTerms[] = {"a4", "a6", "a8", "a10"};
    for (int i = 0; i < 4; ++i)
      if (normalized || s.asphere.a[size_t(i)] != 0)
        out += std::string(" ") + kTerms[i] + " " + format_number(s.asphere.a[size_t(i)]);
    return out;
  }
  }
  return "flat";
}

std::string scene_text(const LensFile& f, bool normalized) {
  const Scene& s = f.scene;
  const Scene def;
  const LensSystem& lens = f.lens;
  std::vector<std::string> items;
  auto want = [&](bool differs) { return normalized || differs; };
  if (want(s.degree != def.degree)) items.push_back("degree " + std::to_string(s.degree));
  if (want(s.lambda_nm != def.lambda_nm)) items.push_back("wavelength " + format_number(s.lambda_nm) + " nm");
  if (want(s.lambda_min_nm != def.lambda_min_nm || s.lambda_max_nm != def.lambda_max_nm))
    items.push_back("band " + format_number(s.lambda_min_nm) + " nm to " + format_number(s.lambda_max_nm) + " nm");
  if (want(s.vary_wavelength || s.vary_zoom)) {
    std::string v = "vary [";
    if (s.vary_wavelength) v += "wavelength";
    if (s.vary_zoom) v += std::string(s.vary_wavelength ? ", " : "") + "zoom";
    items.push_back(v + "]");
  }
  if (want(s.zoom != def.zoom)) {
    if (s.zoom >= 0 && s.zoom < int(lens.zoom_positions.size()))
      items.push_back("zoom " + lens.zoom_positions[size_t(s.zoom)]);
    else items.push_back("zoom " + std::to_string(s.zoom));
  }
  if (want(s.image_path != def.image_path || s.ghosts != def.ghosts)) {
    std::string p = "paths [";
    if (s.image_path) p += "image";
    if (s.ghosts) p += std::string(s.image_path ? ", " : "") + "ghosts";
    items.push_back(p + "]");
  }
  if (want(s.out_sensor_direction != def.out_sensor_direction || s.out_stop_passes != def.out_stop_passes ||
           s.out_transmittance != def.out_transmittance || s.out_jacobian != def.out_jacobian)) {
    std::string o = "outputs [sensor";
    if (s.out_sensor_direction) o += ", sensor_direction";
    if (s.out_stop_passes) o += ", stop_passes";
    if (s.out_transmittance) o += ", transmittance";
    if (s.out_jacobian) o += ", jacobian";
    items.push_back(o + "]");
  }
  if (want(s.tolerance != def.tolerance)) items.push_back("tolerance " + format_number(s.tolerance));
  if (want(s.ghost_threshold != def.ghost_threshold))
    items.push_back("ghost_threshold " + format_number(s.ghost_threshold));
  if (want(s.parameterization != def.parameterization)) items.push_back("inputs " + s.parameterization);
  if (items.empty()) return "";
  std::string out = "\nscene {\n";
  for (auto& i : items) out += "  " + i + "\n";
  return out + "}\n";
}

// Positions are sums of thicknesses: 10 significant digits hide the rounding of the sum.
std::string position(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v == 0 ? 0.0 : v);
  return buf;
}

std::string z_comment(const LensSystem& lens, int i) {
  std::string out = "z ";
  if (lens.zoom_count() == 1) return out + position(lens.vertex_z(i));
  out += "[";
  for (int z = 0; z < lens.zoom_count(); ++z) out += (z ? ", " : "") + position(lens.vertex_z(i, z));
  return out + "]";
}

// Round to 6 significant digits for derived, informational numbers.
std::string approx(double v) {
  if (!std::isfinite(v)) return v > 0 ? "inf" : (v < 0 ? "-inf" : "nan");
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

} // namespace

std::string format_number(double v) {
  if (v == 0) return "0"; // also for -0
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  if (ec != std::errc()) return "nan";
  return std::string(buf, ptr);
}

std::string print_lens(const LensFile& file, const PrintOptions& opt) {
  const LensSystem& lens = file.lens;
  const bool norm = opt.normalized;
  std::string out;
  if (norm) out += "# polyc normalized lens: every default explicit; z and n_d are derived (comments)\n";
  out += "lens " + string_literal(lens.name) + " {\n";
  if (!lens.source.empty() || norm) out += "  source " + string_literal(lens.source) + "\n";
  if (norm) out += "  units mm\n";
  out += "  sensor " + format_number(lens.sensor.width) + " x " + format_number(lens.sensor.height) + "\n";
  if (!lens.zoom_positions.empty()) {
    out += "  zoom [";
    for (size_t i = 0; i < lens.zoom_positions.size(); ++i) out += (i ? ", " : "") + lens.zoom_positions[i];
    out += "]\n";
  }
  out += "\n";

  // One line per surface, fields aligned in columns.
  std::vector<std::array<std::string, 6>> rows;
  for (size_t i = 0; i < lens.surfaces.size(); ++i) {
    const Surface& s = lens.surfaces[i];
    std::array<std::string, 6> r;
    r[0] = s.is_stop ? "stop {" : "surface {";
    r[1] = (s.is_stop && s.shape == SurfaceShape::Flat && !norm) ? "flat" : shape_text(s, norm);
    r[2] = "thickness " + thickness_text(lens, s);
    const bool medium_implied = s.is_stop && s.medium == lens.medium_before(int(i));
    r[3] = (medium_implied && !norm) ? "" : "medium " + medium_text(s.medium);
    r[4] = "semi_aperture " + format_number(s.semi_aperture);
    std::string extra;
    if (s.coating.present && !s.coating.layers.empty()) {
      extra += " coating layers";
      for (std::size_t k = 0; k < s.coating.layers.size(); ++k)
        extra += (k ? ", " : " ") + format_number(s.coating.layers[k].index) + " " +
                 format_number(s.coating.layers[k].thickness_nm) + " nm";
    } else if (s.coating.present)
      extra += " coating quarter_wave index " + format_number(s.coating.index) + " at " +
               format_number(s.coating.design_wavelength_nm) + " nm";
    else if (norm) extra += " coating none";
    if (s.is_stop) {
      if (s.iris.blades > 0) {
        extra += " iris " + std::to_string(s.iris.blades) + " blades";
        if (s.iris.rotation_deg != 0 || norm) extra += " rotation " + format_number(s.iris.rotation_deg) + " deg";
      } else if (norm) {
        extra += " iris circular";
      }
    }
    r[5] = extra.empty() ? "}" : extra.substr(1) + " }";
    if (norm) r[5] += "  # " + z_comment(lens, int(i)) + "  n_d " + approx(s.medium.nd());
    rows.push_back(std::move(r));
  }
  std::array<size_t, 6> width{};
  for (auto& r : rows)
    for (size_t c = 0; c + 1 < r.size(); ++c) width[c] = std::max(width[c], r[c].size());
  for (auto& r : rows) {
    std::string line = "  ";
    for (size_t c = 0; c + 1 < r.size(); ++c) {
      line += r[c];
      line += std::string(width[c] - r[c].size() + 1, ' ');
    }
    line += r[5];
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  if (norm) {
    out += "  # sensor at z " + (lens.zoom_count() == 1 ? position(lens.sensor_z()) : std::string("["));
    if (lens.zoom_count() > 1) {
      for (int z = 0; z < lens.zoom_count(); ++z) out += (z ? ", " : "") + position(lens.sensor_z(z));
      out += "]";
    }
    out += "\n";
    out += "  # surfaces " + std::to_string(lens.surfaces.size()) + ", two-bounce ghosts " +
           std::to_string(two_bounce_ghost_count(lens)) + "\n";
    // Anamorphic lenses (cylinders) have a focus per meridian: y first, then x.
    const bool anamorphic = std::any_of(lens.surfaces.begin(), lens.surfaces.end(), [](const Surface& s) {
      return s.shape == SurfaceShape::CylinderX || s.shape == SurfaceShape::CylinderY;
    });
    for (Meridian m : {Meridian::Y, Meridian::X}) {
      if (m == Meridian::X && !anamorphic) break;
      for (int z = 0; z < lens.zoom_count(); ++z) {
        ParaxialData p = paraxial_data(lens, z, m);
        out += "  # paraxial";
        if (anamorphic) out += m == Meridian::Y ? " y" : " x";
        if (lens.zoom_count() > 1) out += " (" + lens.zoom_positions[size_t(z)] + ")";
        out += ": efl " + approx(p.efl) + "  bfl " + approx(p.bfl) + "  f/" + approx(p.f_number) +
               "  entrance pupil radius " + approx(p.entrance_pupil_radius) + "\n";
      }
    }
  }
  out += "}\n";
  if (opt.with_scene || norm) out += scene_text(file, norm);
  return out;
}

} // namespace polyc::frontend
