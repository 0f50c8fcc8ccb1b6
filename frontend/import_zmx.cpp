// Importer for Zemax OpticStudio sequential .zmx files (ASCII or UTF-16 with/without BOM).
// Reads SURF blocks with TYPE (STANDARD, EVENASPH), CURV, DISZ, GLAS, DIAM (semi-diameter),
// STOP, CONI and PARM (even asphere: PARM 1 = r², 2 = r⁴ ... 5 = r¹⁰), plus NAME, UNIT and GCAT.
// Surface 0 is the object, the last surface the image; everything else is ignored.
#include "frontend/glass_catalog.h"
#include "frontend/load.h"
#include "frontend/media.h"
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

// UTF-16 (LE or BE, detected by BOM or by the zero bytes of ASCII text) → ASCII; characters
// outside ASCII become '?'. Other input is returned as is (a UTF-8 BOM is dropped).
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
    return std::string(b);
  }
  std::string out;
  out.reserve(b.size() / 2);
  for (size_t i = start; i + 1 < b.size(); i += 2) {
    unsigned unit = order == 1 ? (byte(i) | (byte(i + 1) << 8)) : ((byte(i) << 8) | byte(i + 1));
    if (unit >= 0xDC00 && unit < 0xE000) continue; // low surrogate: its pair became one '?'
    out += unit < 0x80 ? char(unit) : '?';
  }
  return out;
}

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
  if (!z.diam) surface_error(z, z.loc, which + ": no DIAM (semi-diameter)", diag);
  else s.semi_aperture = *z.diam * unit;
  s.is_stop = z.stop;
  return s;
}

} // namespace

LensFile import_zmx(std::string_view bytes, const std::string& filename) {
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
  for (size_t i = 1; i + 1 < surfs.size(); ++i) {
    if (std::optional<Surface> s = convert_surface(surfs[i], unit, filename, gcat, diag)) {
      lens.surfaces.push_back(*s);
      map.surfaces.push_back(surfs[i].locs);
    }
  }
  for (size_t i : {size_t(0), surfs.size() - 1})
    if (surfs[i].stop)
      diag.error(surfs[i].loc.line, surfs[i].loc.column,
                 std::string("the ") + (i == 0 ? "object" : "image") + " surface cannot be the stop", 4);
  diag.throw_if_errors();
  map.lens = surfs.front().loc;

  validate(file, map, diag);
  diag.throw_if_errors();
  file.warnings = diag.rendered_warnings();
  return file;
}

} // namespace polyc::frontend
