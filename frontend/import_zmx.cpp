// Importer for Zemax OpticStudio sequential .zmx files (ASCII, UTF-8 or UTF-16 with/without BOM).
// Reads SURF blocks with TYPE (STANDARD, EVENASPH), CURV, DISZ, GLAS, DIAM (semi-diameter),
// STOP, CONI and PARM (even asphere: PARM 1 = r², 2 = r⁴ ... 5 = r¹⁰), plus NAME, UNIT, GCAT,
// the system aperture (ENPD, FNUM, OBNA, FLOA: the stop's size as Zemax sets it) and the
// wavelengths (WAVM / WAVL, PWAV: the scene's wavelength and band). Surface 0 is the object,
// the last surface the image; everything else is ignored.
#include "frontend/glass_catalog.h"
#include "frontend/load.h"
#include "frontend/media.h"
#include "frontend/paraxial.h"
#include "frontend/print.h"
#include "frontend/text_util.h"
#include "frontend/validate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>

namespace polyc::frontend {
namespace {

// One code point as UTF-8.
void append_utf8(std::string& out, unsigned cp) {
  if (cp < 0x80) {
    out += char(cp);
  } else if (cp < 0x800) {
    out += char(0xC0 | (cp >> 6));
    out += char(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += char(0xE0 | (cp >> 12));
    out += char(0x80 | ((cp >> 6) & 0x3F));
    out += char(0x80 | (cp & 0x3F));
  } else {
    out += char(0xF0 | (cp >> 18));
    out += char(0x80 | ((cp >> 12) & 0x3F));
    out += char(0x80 | ((cp >> 6) & 0x3F));
    out += char(0x80 | (cp & 0x3F));
  }
}

// Whether 8-bit text is well-formed UTF-8 (else it is read as Latin-1, as older Windows
// files are written).
bool valid_utf8(std::string_view b) {
  for (size_t i = 0; i < b.size();) {
    const auto c = static_cast<unsigned char>(b[i]);
    const size_t n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (n == 0 || i + n > b.size()) return false;
    for (size_t k = 1; k < n; ++k)
      if ((static_cast<unsigned char>(b[i + k]) >> 6) != 2) return false;
    i += n;
  }
  return true;
}

// The file's text as UTF-8. UTF-16 (LE or BE, detected by BOM or by the zero bytes of ASCII
// text) is decoded with its surrogate pairs ('Ø' stays 'Ø'; an unpaired surrogate becomes
// U+FFFD); a UTF-8 BOM is dropped; 8-bit text that is not UTF-8 is read as Latin-1. Line
// ends (LF or CRLF) are left to split_lines.
std::string decode_zmx_bytes(std::string_view b) {
  auto byte = [&](size_t i) { return static_cast<unsigned char>(b[i]); };
  int order = 0; // 1 = little endian, 2 = big endian
  size_t start = 0;
  if (b.size() >= 2 && byte(0) == 0xFF && byte(1) == 0xFE) {
    order = 1;
    start = 2;
  } else if (b.size() >= 2 && byte(0) == 0xFE && byte(1) == 0xFF) {
    order = 2;
    start = 2;
  } else if (b.size() >= 4 && byte(0) != 0 && byte(1) == 0 && byte(2) != 0 && byte(3) == 0) order = 1;
  else if (b.size() >= 4 && byte(0) == 0 && byte(1) != 0 && byte(2) == 0 && byte(3) != 0) order = 2;
  if (order == 0) {
    if (b.size() >= 3 && byte(0) == 0xEF && byte(1) == 0xBB && byte(2) == 0xBF) b.remove_prefix(3);
    if (valid_utf8(b)) return std::string(b);
    std::string out;
    out.reserve(b.size() + b.size() / 8);
    for (char c : b) append_utf8(out, static_cast<unsigned char>(c));
    return out;
  }
  auto unit_at = [&](size_t i) -> unsigned {
    return order == 1 ? (byte(i) | (byte(i + 1) << 8)) : ((byte(i) << 8) | byte(i + 1));
  };
  std::string out;
  out.reserve(b.size() / 2);
  for (size_t i = start; i + 1 < b.size(); i += 2) {
    const unsigned unit = unit_at(i);
    if (unit >= 0xD800 && unit < 0xDC00 && i + 3 < b.size()) {
      const unsigned low = unit_at(i + 2);
      if (low >= 0xDC00 && low < 0xE000) {
        append_utf8(out, 0x10000 + ((unit - 0xD800) << 10) + (low - 0xDC00));
        i += 2;
        continue;
      }
    }
    append_utf8(out, unit >= 0xD800 && unit < 0xE000 ? 0xFFFD : unit);
  }
  return out;
}

// The system aperture and the wavelengths: the lines before the first SURF that polyc honours.
struct ZmxSystem {
  enum class Aperture { None, EntrancePupil, FNumber, ObjectNA, FloatByStop };
  Aperture aperture = Aperture::None;
  double aperture_value = 0;
  std::string aperture_key; // as written: ENPD, FNUM, OBNA, FLOA
  SourceLoc aperture_loc;
  std::map<int, double> wavelengths_um; // slot (1-based) → wavelength in µm
  SourceLoc wavelength_loc;
  int primary = 1; // PWAV: the primary slot
  SourceLoc primary_loc;
};

struct ZmxSurface {
  int number = 0;
  SourceLoc loc;
  std::string type = "STANDARD";
  SourceLoc type_loc;
  double curv = 0;
  std::optional<double> disz;
  bool disz_infinite = false;
  std::vector<Word> glas; // the GLAS line's words after the keyword
  std::optional<double> diam;
  bool stop = false;
  double coni = 0;
  std::map<int, double> parm;
  SurfaceFieldLocs locs;
  int parm_line = 0;
};

// One keyword line: its words, and where messages about them go.
struct ZmxLine {
  const TextLine& text;
  const std::vector<Word>& words;
  const std::string& filename;
  DiagnosticEngine& diag;

  std::string_view key() const { return words[0].text; }
  SourceLoc here(const Word& word) const { return SourceLoc{filename, text.number, word.column}; }
  // Where the keyword's value is written (the keyword itself when the value is missing).
  SourceLoc value_loc() const { return words.size() > 1 ? here(words[1]) : here(words[0]); }
  std::optional<double> number_at(size_t k, std::string_view what) const {
    if (k >= words.size()) {
      diag.error(text.number, words[0].column, std::string(key()) + " needs " + std::string(what), int(key().size()));
      return std::nullopt;
    }
    auto v = parse_number(words[k].text);
    if (!v)
      diag.error(text.number, words[k].column, "expected " + std::string(what) + ", found " + quote(words[k].text),
                 int(words[k].text.size()));
    return v;
  }
};

// `SURF n` opens the next surface block; surfaces are numbered 0, 1, 2, ... Returns false
// when there are too many to read on.
bool read_surf(const ZmxLine& line, std::vector<ZmxSurface>& surfs) {
  const std::vector<Word>& w = line.words;
  auto n = w.size() > 1 ? parse_integer(w[1].text) : std::nullopt;
  if (!n) {
    line.diag.error(line.text.number, w[0].column, "SURF needs the surface number, e.g. SURF 1", 4);
    return true;
  }
  if (*n != long(surfs.size())) {
    line.diag.error(line.text.number, w[1].column,
                    "surfaces must be numbered 0, 1, 2, ... in order: expected SURF " + std::to_string(surfs.size()) +
                        ", found SURF " + std::string(w[1].text));
    return true;
  }
  if (int(surfs.size()) > kMaxSurfaces + 1) {
    line.diag.error(line.text.number, w[0].column, "too many surfaces (at most " + std::to_string(kMaxSurfaces) + ")");
    return false;
  }
  ZmxSurface s;
  s.number = int(*n);
  s.loc = line.here(w[0]);
  surfs.push_back(s);
  return true;
}

// `NAME` before the first surface: the lens's source (the rest of the line, as written).
void read_name(const ZmxLine& line, LensSystem& lens) {
  std::string_view text = line.text.text;
  size_t p = text.find("NAME") + 4;
  std::string_view name = text.substr(p);
  while (!name.empty() && (name.front() == ' ' || name.front() == '\t')) name.remove_prefix(1);
  while (!name.empty() && (name.back() == ' ' || name.back() == '\t')) name.remove_suffix(1);
  if (!name.empty()) lens.source = clean_text(name);
}

// `UNIT` before the first surface: mm per file unit.
void read_unit(const ZmxLine& line, double& unit) {
  const std::vector<Word>& w = line.words;
  const int n = line.text.number;
  if (w.size() < 2) {
    line.diag.error(n, w[0].column, "UNIT needs the lens unit (MM, CM, IN or METER)", 4);
    return;
  }
  std::string_view u = w[1].text;
  if (u == "MM") unit = 1;
  else if (u == "CM") unit = 10;
  else if (u == "IN") unit = 25.4;
  else if (u == "METER" || u == "M") unit = 1000;
  else
    line.diag.error(n, w[1].column, "unknown lens unit " + quote(u) + ": expected MM, CM, IN or METER", int(u.size()));
}

// ENPD d | FNUM f | OBNA na | FLOA: the system aperture (the last one given counts; a second
// one is reported).
void read_aperture(const ZmxLine& line, ZmxSystem& sys) {
  const std::string_view key = line.key();
  ZmxSystem::Aperture kind = key == "ENPD"   ? ZmxSystem::Aperture::EntrancePupil
                             : key == "FNUM" ? ZmxSystem::Aperture::FNumber
                             : key == "OBNA" ? ZmxSystem::Aperture::ObjectNA
                                             : ZmxSystem::Aperture::FloatByStop;
  double value = 0;
  if (kind != ZmxSystem::Aperture::FloatByStop) {
    auto v = line.number_at(1, key == "ENPD"   ? "the entrance pupil diameter"
                               : key == "FNUM" ? "the image-space F/#"
                                               : "the object-space numerical aperture");
    if (!v) return;
    if (!(*v > 0)) {
      line.diag.error(line.text.number, line.words[1].column,
                      std::string(key) + " must be positive, got " + std::string(line.words[1].text),
                      int(line.words[1].text.size()));
      return;
    }
    value = *v;
  }
  if (sys.aperture != ZmxSystem::Aperture::None && sys.aperture_key != key)
    line.diag.warning(line.text.number, line.words[0].column,
                      "a second system aperture (" + std::string(key) + " after " + sys.aperture_key + " on line " +
                          std::to_string(sys.aperture_loc.line) + "): " + std::string(key) + " is used",
                      int(key.size()));
  sys.aperture = kind;
  sys.aperture_value = value;
  sys.aperture_key = std::string(key);
  sys.aperture_loc = line.here(line.words[0]);
}

// WAVM slot λ[µm] [weight] (OpticStudio), WAVL λ1 λ2 ... [µm] (older files), PWAV slot.
void read_wavelengths(const ZmxLine& line, ZmxSystem& sys) {
  const std::string_view key = line.key();
  if (key == "PWAV") {
    auto n = line.words.size() > 1 ? parse_integer(line.words[1].text) : std::nullopt;
    if (!n || *n < 1 || *n > 24) {
      line.diag.error(line.text.number, line.words[0].column, "PWAV needs the primary wavelength's number, 1 to 24", 4);
      return;
    }
    sys.primary = int(*n);
    sys.primary_loc = line.here(line.words[0]);
    return;
  }
  auto set = [&](int slot, size_t word) {
    auto v = line.number_at(word, "the wavelength in micrometres");
    if (!v) return;
    if (!(*v >= 0.2 && *v <= 3.0)) {
      line.diag.error(line.text.number, line.words[word].column,
                      "wavelength " + std::string(line.words[word].text) +
                          " µm is outside 0.2–3 µm (Zemax writes wavelengths in micrometres)",
                      int(line.words[word].text.size()));
      return;
    }
    sys.wavelengths_um[slot] = *v;
    if (sys.wavelength_loc.line == 0) sys.wavelength_loc = line.here(line.words[0]);
  };
  if (key == "WAVM") {
    auto n = line.words.size() > 1 ? parse_integer(line.words[1].text) : std::nullopt;
    if (!n || *n < 1 || *n > 24) {
      line.diag.error(line.text.number, line.words[0].column,
                      "WAVM needs the wavelength's number (1 to 24) and its value in µm, e.g. WAVM 1 0.5876 1", 4);
      return;
    }
    set(int(*n), 2);
  } else { // WAVL: every value in order
    for (size_t k = 1; k < line.words.size() && k <= 24; ++k) set(int(k), k);
  }
}

// A keyword inside a SURF block. Every other keyword (COMM, COAT, FLAP, HIDE, ...) does not
// change the optics we model.
void read_surface_field(const ZmxLine& line, ZmxSurface& s) {
  const std::vector<Word>& w = line.words;
  const std::string_view key = line.key();
  if (key == "TYPE") {
    if (w.size() > 1) s.type = std::string(w[1].text);
    s.type_loc = line.value_loc();
  } else if (key == "CURV") {
    s.locs.radius = line.value_loc();
    if (auto v = line.number_at(1, "the curvature (1/length)")) s.curv = *v;
  } else if (key == "DISZ") {
    s.locs.thickness = line.value_loc();
    if (w.size() > 1 && w[1].text == "INFINITY") s.disz_infinite = true;
    else if (auto v = line.number_at(1, "the thickness")) s.disz = *v;
  } else if (key == "GLAS") {
    s.glas.assign(w.begin() + 1, w.end());
    s.locs.medium = line.value_loc();
  } else if (key == "DIAM") {
    s.locs.semi_aperture = line.value_loc();
    if (auto v = line.number_at(1, "the semi-diameter")) s.diam = *v;
  } else if (key == "STOP") {
    s.stop = true;
  } else if (key == "CONI") {
    if (auto v = line.number_at(1, "the conic constant")) s.coni = *v;
  } else if (key == "PARM") {
    auto i = w.size() > 1 ? parse_integer(w[1].text) : std::nullopt;
    if (!i || *i < 0 || *i > 64) {
      line.diag.error(line.text.number, w[0].column, "PARM needs a parameter number and a value, e.g. PARM 2 1.5E-5",
                      4);
      return;
    }
    if (auto v = line.number_at(2, "the parameter value")) s.parm[int(*i)] = *v;
    s.parm_line = line.text.number;
  }
}

// An error about a surface, at the field's location or else at its SURF line.
void surface_error(const ZmxSurface& z, const SourceLoc& l, std::string msg, DiagnosticEngine& diag) {
  const SourceLoc& at = l.line > 0 ? l : z.loc;
  diag.error(at.line, at.column, std::move(msg), 4);
}

std::string surface_label(const ZmxSurface& z) { return "SURF " + std::to_string(z.number); }

// Shape: flat or spherical from CURV; an even asphere from CONI and PARM 2..5 (r⁴ … r¹⁰).
void convert_shape(const ZmxSurface& z, double unit, const std::string& filename, Surface& s, DiagnosticEngine& diag) {
  const std::string which = surface_label(z);
  if (z.curv == 0) {
    s.shape = SurfaceShape::Flat;
  } else {
    s.shape = SurfaceShape::Spherical;
    s.radius = unit / z.curv;
  }
  bool asphere = z.coni != 0;
  if (z.type == "EVENASPH") {
    const SourceLoc parm_loc{filename, z.parm_line, 1};
    for (auto& [k, v] : z.parm) {
      if (v == 0) continue;
      if (k == 1) {
        surface_error(z, parm_loc, which + ": PARM 1 (the r² term) is not supported: fold it into the curvature", diag);
      } else if (k >= 2 && k <= 5) {
        s.asphere.a[size_t(k - 2)] = v * std::pow(unit, 1 - 2 * k);
        asphere = true;
      } else if (k <= 8) {
        surface_error(z, parm_loc,
                      which + ": PARM " + std::to_string(k) + " (r^" + std::to_string(2 * k) +
                          ") is beyond A10, the highest even-asphere term polyc models",
                      diag);
      }
    }
  }
  if (asphere) {
    s.shape = SurfaceShape::Asphere;
    s.asphere.conic = z.coni;
  }
}

// "549454 (nd 1.5486, Vd 45.4)", with the catalog's long numbers cut to six digits.
std::string glass_numbers(double nd, double vd) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%06d (nd %.6g, Vd %.4g)", glass_code(nd, vd), nd, vd);
  return buf;
}

// The medium after the surface. A named glass is looked up by name only, in the file's GCAT
// catalogs first, then in every bundled one: Zemax ignores the nd/Vd fields of a catalog glass
// (they are often its defaults 1.5/40), so they never define one. A name no catalog lists is
// matched by its glass code to the nearest catalog glass, with a warning; else it is an error.
// ___BLANK is Zemax's model glass: its nd/Vd are the glass.
void convert_medium(const ZmxSurface& z, const std::vector<std::string>& gcat, Surface& s, DiagnosticEngine& diag) {
  const std::string which = surface_label(z);
  if (z.glas.empty()) {
    s.medium = make_air();
    return;
  }
  std::string_view name = z.glas[0].text;
  auto num = [&](size_t k) { return k < z.glas.size() ? parse_number(z.glas[k].text) : std::nullopt; };
  const auto nd = num(3), vd = num(4);
  const SourceLoc& at = z.locs.medium.line > 0 ? z.locs.medium : z.loc;
  const int length = int(std::min<size_t>(name.size(), 64));
  if (name == "MIRROR") {
    surface_error(z, z.locs.medium, which + ": mirrors are not supported (GLAS MIRROR)", diag);
    return;
  }
  if (name == "___BLANK") {
    if (nd && vd && *nd >= 1 && *vd > 0) s.medium = make_abbe(*nd, *vd, "");
    else if (nd && *nd >= 1) s.medium = make_constant(*nd, "");
    else surface_error(z, z.locs.medium, which + ": the model glass (GLAS ___BLANK) gives no nd", diag);
    return;
  }
  std::optional<Glass> g;
  for (const std::string& maker : gcat)
    if (!g) g = find_glass(maker + ":" + std::string(name));
  if (!g) {
    g = find_glass(name);
    if (g && !gcat.empty()) {
      std::string cats;
      for (const std::string& c : gcat) cats += " " + c;
      diag.warning(at.line, at.column,
                   which + ": glass " + quote(clean_text(name, 64)) + " is in none of the file's catalogs (GCAT" +
                       cats + "); using " + g->maker + " " + g->name + " " +
                       glass_numbers(g->dispersion.nd, g->dispersion.vd),
                   length);
    }
  }
  if (g) {
    s.medium = make_catalog(*g);
    return;
  }
  const std::string shown = quote(clean_text(name, 64));
  if (nd && vd) {
    if (auto match = match_glass_code(*nd, *vd, name)) {
      s.medium = make_catalog(*match);
      diag.warning(at.line, at.column,
                   which + ": glass " + shown + " is in no bundled catalog; using " + match->maker + " " + match->name +
                       " " + glass_numbers(match->dispersion.nd, match->dispersion.vd) +
                       ", the catalog glass nearest by glass code to the GLAS line's " + glass_numbers(*nd, *vd),
                   length);
      return;
    }
  }
  std::string msg = which + ": " + unknown_glass_message(clean_text(name, 64)) + ": no bundled catalog (";
  for (size_t k = 0; k < glass_makers().size(); ++k) msg += (k ? " " : "") + glass_makers()[k];
  msg += ") lists it";
  if (nd && vd && glass_code(*nd, *vd) != 0)
    msg += ", and no catalog glass is within 0.001 in nd and 0.5 in Vd of the GLAS line's " + glass_numbers(*nd, *vd) +
           " (for a named glass Zemax ignores those fields)";
  else msg += ", and the GLAS line gives no nd/Vd to match it by its glass code";
  diag.error(at.line, at.column, msg + "; write a catalog name (OHARA:S-BAH11) or a model glass (GLAS ___BLANK)",
             length);
}

// One lens surface (not the object or the image) in millimetres; nullopt for a surface type
// polyc does not model. Missing data is reported, the surface is still returned.
std::optional<Surface> convert_surface(const ZmxSurface& z, double unit, const std::string& filename,
                                       const std::vector<std::string>& gcat, DiagnosticEngine& diag) {
  const std::string which = surface_label(z);
  if (z.type != "STANDARD" && z.type != "EVENASPH") {
    surface_error(z, z.type_loc,
                  which + ": surface type " + quote(z.type) + " is not supported: only STANDARD and EVENASPH", diag);
    return std::nullopt;
  }
  Surface s;
  s.loc = z.loc;
  convert_shape(z, unit, filename, s, diag);
  if (z.disz_infinite)
    surface_error(z, z.locs.thickness, which + ": an infinite thickness (DISZ INFINITY) inside the lens", diag);
  else if (!z.disz) surface_error(z, z.loc, which + ": no DISZ (thickness)", diag);
  else s.thickness = {*z.disz * unit};
  convert_medium(z, gcat, s, diag);
  if (z.diam) s.semi_aperture = *z.diam * unit;
  else if (!z.stop) surface_error(z, z.loc, which + ": no DIAM (semi-diameter)", diag); // the stop: the system aperture
  s.is_stop = z.stop;
  return s;
}

// Six significant digits, for messages.
std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v == 0 ? 0.0 : v);
  return buf;
}

// The stop's semi-aperture that the system aperture sets: Zemax traces the paraxial marginal
// ray from the entrance pupil (ENPD; FNUM gives EPD = EFL / F#, the infinite-conjugate image
// F/#) or from the axial object point (OBNA, u = tan asin(NA / n)) to the stop. nullopt (with
// an error) when it cannot.
std::optional<double> stop_from_system_aperture(const LensSystem& lens, int stop, const ZmxSystem& sys,
                                                std::optional<double> object_distance, double lambda_nm,
                                                DiagnosticEngine& diag) {
  const SourceLoc& at = sys.aperture_loc;
  const int key_len = int(sys.aperture_key.size());
  // The paraxial height at the stop plane of a ray entering as (y, nu) at the first vertex.
  auto height_at_stop = [&](ParaxialRay ray) {
    ParaxialRay r = trace_paraxial(lens, ray, 0, stop, 0, Meridian::Y, lambda_nm);
    double y = r.y;
    if (stop > 0)
      y += lens.surfaces[size_t(stop) - 1].thickness_at(0) * r.nu / lens.medium_before(stop).index(lambda_nm);
    return y;
  };
  if (sys.aperture == ZmxSystem::Aperture::ObjectNA) {
    const double n = lens.object_medium.index(lambda_nm);
    if (!object_distance) {
      diag.error(at.line, at.column,
                 "OBNA (object-space numerical aperture) needs an object at a finite distance; the object is at "
                 "infinity (SURF 0 DISZ INFINITY): use ENPD or FNUM",
                 key_len);
      return std::nullopt;
    }
    if (!(sys.aperture_value < n)) {
      diag.error(at.line, at.column,
                 "OBNA " + format_number(sys.aperture_value) + " is not below the object index " + format_number(n),
                 key_len);
      return std::nullopt;
    }
    const double u = std::tan(std::asin(sys.aperture_value / n));
    return std::abs(height_at_stop({*object_distance * u, n * u}));
  }
  double epd = sys.aperture_value;
  if (sys.aperture == ZmxSystem::Aperture::FNumber) {
    const ParaxialData d = paraxial_data(lens, 0, Meridian::Y, lambda_nm);
    if (d.afocal) {
      diag.error(at.line, at.column, "FNUM: the lens is afocal (no focal length); use ENPD", key_len);
      return std::nullopt;
    }
    epd = std::abs(d.efl) / sys.aperture_value;
  }
  // A ray parallel to the axis at the pupil's rim height (its height at the first vertex too).
  return std::abs(height_at_stop({0.5 * epd, 0.0}));
}

// Honours the system aperture: the stop's size follows it (a DIAM on the stop that disagrees
// is reported, and the system aperture wins, as in Zemax). FLOA or none: the stop's DIAM.
void apply_system_aperture(LensSystem& lens, const std::vector<const ZmxSurface*>& zsurf, const ZmxSystem& sys,
                           std::optional<double> object_distance, double lambda_nm, DiagnosticEngine& diag) {
  int stop = -1;
  for (size_t i = 0; i < lens.surfaces.size(); ++i)
    if (lens.surfaces[i].is_stop && stop < 0) stop = int(i);
  if (stop < 0) return; // validate() reports it
  const ZmxSurface& z = *zsurf[size_t(stop)];
  Surface& s = lens.surfaces[size_t(stop)];
  if (sys.aperture == ZmxSystem::Aperture::None || sys.aperture == ZmxSystem::Aperture::FloatByStop) {
    if (!z.diam)
      surface_error(z, z.loc,
                    surface_label(z) + ": the stop has no DIAM (semi-diameter) and the file no system aperture "
                                       "(ENPD, FNUM or OBNA): its size is unknown",
                    diag);
    return;
  }
  std::optional<double> h = stop_from_system_aperture(lens, stop, sys, object_distance, lambda_nm, diag);
  if (!h) return;
  if (!(*h > 0) || !std::isfinite(*h)) {
    diag.error(sys.aperture_loc.line, sys.aperture_loc.column,
               sys.aperture_key + ": the paraxial marginal ray does not reach the stop (height " + format_number(*h) +
                   " mm there)",
               int(sys.aperture_key.size()));
    return;
  }
  if (z.diam && std::abs(s.semi_aperture - *h) > 1e-6 * std::max(1.0, *h)) {
    const SourceLoc& l = z.locs.semi_aperture.line > 0 ? z.locs.semi_aperture : z.loc;
    diag.warning(l.line, l.column,
                 surface_label(z) + ": the stop's DIAM " + short_number(s.semi_aperture) + " mm is replaced by " +
                     short_number(*h) + " mm, the semi-aperture the system aperture " + sys.aperture_key + " " +
                     format_number(sys.aperture_value) + " (line " + std::to_string(sys.aperture_loc.line) +
                     ") sets, as in Zemax (write FLOA for a stop sized by its DIAM)",
                 4);
  }
  s.semi_aperture = *h;
}

// PWAV and WAVM/WAVL: the primary wavelength becomes the scene's fixed wavelength, and the span
// of the file's wavelengths (two or more) its band.
void apply_wavelengths(const ZmxSystem& sys, Scene& scene, DiagnosticEngine& diag) {
  if (sys.wavelengths_um.empty()) {
    if (sys.primary_loc.line > 0 && sys.primary != 1)
      diag.warning(sys.primary_loc.line, sys.primary_loc.column,
                   "PWAV " + std::to_string(sys.primary) + " but the file lists no wavelengths; using " +
                       format_number(scene.lambda_nm) + " nm",
                   4);
    return;
  }
  auto primary = sys.wavelengths_um.find(sys.primary);
  if (primary == sys.wavelengths_um.end()) {
    const SourceLoc& at = sys.primary_loc.line > 0 ? sys.primary_loc : sys.wavelength_loc;
    diag.error(at.line, at.column,
               "the primary wavelength PWAV " + std::to_string(sys.primary) + " is not among the file's " +
                   std::to_string(sys.wavelengths_um.size()) + " wavelengths",
               4);
    return;
  }
  // µm → nm without the rounding of the product (0.5875618 µm is 587.5618 nm, not ...0001).
  auto nm = [](double um) { return std::round(um * 1e12) / 1e9; };
  scene.lambda_nm = nm(primary->second);
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& [slot, um] : sys.wavelengths_um) {
    lo = std::min(lo, nm(um));
    hi = std::max(hi, nm(um));
  }
  if (hi > lo) {
    scene.lambda_min_nm = lo;
    scene.lambda_max_nm = hi;
  }
}

} // namespace

LensFile import_zmx(std::string_view bytes, const std::string& filename, const LoadOptions& options) {
  check_file_size(filename, bytes.size(), 2 * kMaxFileBytes); // UTF-16 doubles the bytes
  const std::string text = decode_zmx_bytes(bytes);
  DiagnosticEngine diag(filename, text);
  LensFile file;
  LensSystem& lens = file.lens;
  lens.name = lens_name_from_path(filename);

  // Read the keyword lines: system data before the first SURF, then one block per surface.
  double unit = 1.0; // mm per file unit
  std::vector<ZmxSurface> surfs;
  std::vector<std::string> gcat; // the file's glass catalogs, searched first in this order
  bool sequential = true;
  ZmxSystem sys;
  for (const TextLine& tl : split_lines(text)) {
    const std::vector<Word> w = split_words(tl.text);
    if (w.empty()) continue;
    const ZmxLine line{tl, w, filename, diag};
    const std::string_view key = line.key();
    if (key == "SURF") {
      if (!read_surf(line, surfs)) break;
    } else if (key == "NAME" && surfs.empty()) {
      read_name(line, lens);
    } else if (key == "MODE" && w.size() > 1 && w[1].text != "SEQ") {
      diag.error(tl.number, w[1].column, "only sequential systems (MODE SEQ) can be imported", int(w[1].text.size()));
      sequential = false;
    } else if (key == "UNIT" && surfs.empty()) {
      read_unit(line, unit);
    } else if ((key == "ENPD" || key == "FNUM" || key == "OBNA" || key == "FLOA") && surfs.empty()) {
      read_aperture(line, sys);
    } else if ((key == "WAVM" || key == "WAVL" || key == "PWAV") && surfs.empty()) {
      read_wavelengths(line, sys);
    } else if (key == "GCAT" && surfs.empty()) {
      for (size_t k = 1; k < w.size() && gcat.size() < 16; ++k) gcat.push_back(std::string(w[k].text.substr(0, 32)));
    } else if (!surfs.empty()) {
      read_surface_field(line, surfs.back());
    } // else: system-level data we do not need
  }
  if (!sequential) diag.throw_if_errors();
  if (surfs.size() < 3 && !diag.has_errors())
    diag.error(1, 1,
               "a lens needs an object surface (SURF 0), at least one lens surface and the image surface; found " +
                   std::to_string(surfs.size()) + " SURF blocks");
  diag.throw_if_errors();

  // The lens surfaces between the object (SURF 0) and the image (the last SURF).
  SourceMap map;
  std::vector<const ZmxSurface*> lens_surfs; // the .zmx block of each lens surface
  for (size_t i = 1; i + 1 < surfs.size(); ++i) {
    if (std::optional<Surface> s = convert_surface(surfs[i], unit, filename, gcat, diag)) {
      lens.surfaces.push_back(*s);
      map.surfaces.push_back(surfs[i].locs);
      lens_surfs.push_back(&surfs[i]);
    }
  }
  for (size_t i : {size_t(0), surfs.size() - 1})
    if (surfs[i].stop)
      diag.error(surfs[i].loc.line, surfs[i].loc.column,
                 std::string("the ") + (i == 0 ? "object" : "image") + " surface cannot be the stop", 4);
  apply_wavelengths(sys, file.scene, diag);
  diag.throw_if_errors();
  // The system aperture, traced at the primary wavelength from the object (SURF 0's DISZ).
  std::optional<double> object_distance;
  if (surfs.front().disz && !surfs.front().disz_infinite) object_distance = *surfs.front().disz * unit;
  apply_system_aperture(lens, lens_surfs, sys, object_distance, file.scene.lambda_nm, diag);
  diag.throw_if_errors();
  map.lens = surfs.front().loc;
  finish_lens(file, map, diag, options);
  return file;
}

} // namespace polyc::frontend
