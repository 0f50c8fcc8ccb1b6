// Importer for the Hanika .fx lens tables of the polynomial-optics research code:
//   radius thickness material [nd Vd] housing-radius [ignored columns] [#!aspheric=k,A4,A6,A8,A10]
// `iris` is the stop, `cx_` marks a cylinder curved in x (→ SurfaceShape::CylinderY), a/b/c
// thicknesses are zoom positions short/mid/long (a/b: long = short), `BFL` is the paraxial
// back focus, `#!scale s` scales every length after it, |radius| >= 1e4 stands for flat.
#include "frontend/load.h"
#include "frontend/media.h"
#include "frontend/paraxial.h"
#include "frontend/repair.h"
#include "frontend/text_util.h"
#include "frontend/validate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

namespace polyc::frontend {
namespace {

constexpr double kFlatRadius = 1e4; // |radius| at or above this is a plane in .fx files
constexpr std::string_view kAsphericDirective = "#!aspheric=";

struct FxRow {
  Surface surface;
  SurfaceFieldLocs locs;
  bool bfl = false; // thickness is `BFL`
  bool missing_housing = false;
  int line = 0;
};

// What the line-by-line read carries from one line to the next.
struct FxTable {
  std::vector<FxRow> rows;
  double scale = 1.0;           // the last `#!scale`
  int max_positions = 1;        // zoom positions: the most thickness values on one line
  bool warned_columns = false;  // extra columns are reported once
  Medium previous = make_air(); // the medium an `iris` keeps
};

// One surface line: its words, and where messages about them go.
struct FxLine {
  const TextLine& text;
  const std::vector<Word>& words;
  const std::string& filename;
  DiagnosticEngine& diag;

  SourceLoc loc(const Word& word) const { return SourceLoc{filename, text.number, word.column}; }
  void bad(const Word& word, std::string message) const {
    diag.error(text.number, word.column, std::move(message), int(word.text.size()));
  }
};

// An `#!aspheric=` directive found in a line's comment.
struct AsphericText {
  std::string_view values; // what follows the `=`, up to a blank or '#'
  int column = 0;          // of the values
};

// Strips a trailing comment (`#...` other than `#!aspheric=`, or `//...`); returns the
// aspheric directive, if any.
std::string_view strip_comment(std::string_view line, AsphericText* aspheric) {
  *aspheric = {};
  for (size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '#' || (line[i] == '/' && i + 1 < line.size() && line[i + 1] == '/')) {
      std::string_view rest = line.substr(i);
      if (rest.starts_with(kAsphericDirective)) {
        std::string_view dir = rest.substr(kAsphericDirective.size());
        size_t end = dir.find_first_of(" \t#");
        aspheric->values = dir.substr(0, end);
        aspheric->column = int(i + kAsphericDirective.size()) + 1;
      }
      return line.substr(0, i);
    }
  }
  return line;
}

// `#!scale s`: every length after it is multiplied by s.
void read_scale(std::string_view body, const TextLine& tl, int column, FxTable& table, DiagnosticEngine& diag) {
  auto w = split_words(body.substr(7));
  auto s = w.empty() ? std::nullopt : parse_number(w[0].text);
  if (!s || !(*s > 0) || *s > 1e6)
    diag.error(tl.number, column, "`#!scale` needs a positive factor, e.g. #!scale 0.5", 7);
  else table.scale = *s;
}

// The first plain comment above the table names the lens's source (the patent); directives
// (`#!`) and the focal-length and field-of-view notes (`#EFL`, `#FOV`) do not.
void read_source_comment(std::string_view body, const FxTable& table, LensSystem& lens) {
  if (!lens.source.empty() || !table.rows.empty() || body.starts_with("#!") || body.starts_with("#EFL") ||
      body.starts_with("#FOV"))
    return;
  std::string_view s = body.substr(body[0] == '#' ? 1 : 2);
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '#')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  lens.source = clean_text(s);
}

// Thickness values t | a/b | a/b/c (mm before scaling); nullopt when malformed.
std::optional<std::vector<double>> parse_thickness(std::string_view t, double scale) {
  std::vector<double> values;
  while (true) {
    size_t slash = t.find('/');
    auto v = parse_number(t.substr(0, slash));
    if (!v) return std::nullopt;
    values.push_back(*v * scale);
    if (slash == std::string_view::npos) return values;
    t.remove_prefix(slash + 1);
    if (values.size() >= 3) return std::nullopt;
  }
}

// Column 2: the thickness, zoom values or `BFL`.
bool read_thickness(const FxLine& line, size_t k, FxTable& table, FxRow& row) {
  const std::vector<Word>& w = line.words;
  if (k >= w.size()) {
    line.bad(w[k - 1], "missing the thickness column after the radius");
    return false;
  }
  row.locs.thickness = line.loc(w[k]);
  if (iequals(w[k].text, "BFL")) {
    row.bfl = true;
    row.surface.thickness = {0};
    return true;
  }
  auto t = parse_thickness(w[k].text, table.scale);
  if (!t) {
    line.bad(w[k], "expected the thickness (mm): a number, short/mid[/long] zoom values like 8.78/26.15/32.85, "
                   "or BFL; found " +
                       quote(w[k].text));
    return false;
  }
  row.surface.thickness = std::move(*t);
  table.max_positions = std::max(table.max_positions, int(row.surface.thickness.size()));
  return true;
}

// Column 3 on: the material — air, iris (the stop, in the medium before it) or a glass name
// with its nd and Vd, `cx_` in front for a cylinder. Advances k past what it read.
bool read_material(const FxLine& line, size_t& k, FxTable& table, FxRow& row, bool& cylinder) {
  const std::vector<Word>& w = line.words;
  Surface& s = row.surface;
  if (k >= w.size()) {
    line.bad(w[k - 1], "missing the material column (air, iris, or a glass name followed by nd Vd)");
    return false;
  }
  std::string_view mat = w[k].text;
  row.locs.medium = line.loc(w[k]);
  cylinder = false;
  if (mat.size() > 3 && iequals(mat.substr(0, 3), "cx_")) {
    cylinder = true;
    mat.remove_prefix(3);
  }
  const Word& mat_word = w[k];
  ++k;
  if (iequals(mat, "air")) {
    s.medium = make_air();
  } else if (iequals(mat, "iris")) {
    s.is_stop = true;
    s.medium = table.previous;
  } else {
    auto nd = k < w.size() ? parse_number(w[k].text) : std::nullopt;
    auto vd = k + 1 < w.size() ? parse_number(w[k + 1].text) : std::nullopt;
    if (!nd || !vd) {
      const Word& at = k < w.size() ? (nd ? w[std::min(k + 1, w.size() - 1)] : w[k]) : mat_word;
      line.bad(at,
               "glass " + quote(mat) + " must be followed by its nd and Vd, e.g. " + std::string(mat) + " 1.691 54.8");
      return false;
    }
    s.medium = make_abbe(*nd, *vd, iequals(mat, "abbe") ? "" : clean_text(mat, 64));
    k += 2;
  }
  table.previous = s.medium;
  return true;
}

// The housing radius (clear semi-aperture), when the line has one; later columns are ignored.
bool read_housing(const FxLine& line, size_t k, FxTable& table, FxRow& row) {
  const std::vector<Word>& w = line.words;
  if (k >= w.size()) {
    row.missing_housing = true;
    return true;
  }
  row.locs.semi_aperture = line.loc(w[k]);
  auto h = parse_number(w[k].text);
  if (!h) {
    line.bad(w[k], "expected the housing radius (clear semi-aperture, mm), found " + quote(w[k].text));
    return false;
  }
  row.surface.semi_aperture = *h * table.scale;
  ++k;
  if (k < w.size() && !table.warned_columns) {
    line.diag.warning(line.text.number, w[k].column, "columns after the housing radius are ignored",
                      int(w[k].text.size()));
    table.warned_columns = true;
  }
  return true;
}

// One surface line → a row; nullopt after an error about it.
std::optional<FxRow> read_surface(const FxLine& line, FxTable& table) {
  const std::vector<Word>& w = line.words;
  FxRow row;
  row.line = line.text.number;
  Surface& s = row.surface;
  s.loc = line.loc(w[0]);
  // Column 1: the radius.
  auto r = parse_number(w[0].text);
  row.locs.radius = line.loc(w[0]);
  if (!r) {
    line.bad(w[0], "expected the radius of curvature (mm) as the first column, found " + quote(w[0].text) +
                       "; a surface line reads: radius thickness material [nd Vd] housing-radius");
    return std::nullopt;
  }
  if (*r == 0) line.bad(w[0], "radius 0 is not a surface; .fx files write a plane as a large radius (e.g. 100000)");
  size_t k = 1;
  if (!read_thickness(line, k, table, row)) return std::nullopt;
  ++k;
  bool cylinder = false;
  if (!read_material(line, k, table, row, cylinder)) return std::nullopt;
  if (!read_housing(line, k, table, row)) return std::nullopt;
  // The shape follows from the radius and the `cx_` mark.
  s.radius = *r * table.scale;
  if (std::abs(*r) >= kFlatRadius) {
    s.shape = SurfaceShape::Flat;
    s.radius = 0;
  } else {
    s.shape = cylinder ? SurfaceShape::CylinderY : SurfaceShape::Spherical;
  }
  return row;
}

// k,A4,A6,A8,A10: five comma-separated numbers (a trailing comma is tolerated); empty otherwise.
std::vector<double> parse_aspheric_terms(std::string_view a) {
  std::vector<double> v;
  while (!a.empty() && v.size() < 6) {
    size_t comma = a.find(',');
    auto x = parse_number(a.substr(0, comma));
    if (!x) return {};
    v.push_back(*x);
    if (comma == std::string_view::npos) break;
    a.remove_prefix(comma + 1);
  }
  if (v.size() != 5) return {};
  return v;
}

// `#!aspheric=k,A4,A6,A8,A10` turns the surface into an even asphere.
void apply_aspheric(const AsphericText& aspheric, int line, double scale, Surface& s, DiagnosticEngine& diag) {
  const std::vector<double> v = parse_aspheric_terms(aspheric.values);
  if (v.empty()) {
    diag.error(line, aspheric.column, "`#!aspheric=` needs five comma-separated numbers: k,A4,A6,A8,A10", 11);
    return;
  }
  if (s.shape == SurfaceShape::CylinderY) {
    diag.error(line, aspheric.column, "a cx_ cylinder cannot also be aspheric");
    return;
  }
  s.shape = SurfaceShape::Asphere;
  s.asphere.conic = v[0];
  // A_2k scales as length^(1-2k) under `#!scale`.
  for (int i = 0; i < 4; ++i) s.asphere.a[size_t(i)] = v[size_t(i) + 1] * std::pow(scale, -(2 * i + 3));
}

// Zoom positions: short/mid/long; two values mean long = short (the format's rule).
void complete_zoom_positions(FxTable& table, LensSystem& lens) {
  if (table.max_positions > 1) lens.zoom_positions = {"short", "mid", "long"};
  for (FxRow& row : table.rows) {
    auto& t = row.surface.thickness;
    if (table.max_positions > 1 && t.size() == 2) t.push_back(t[0]);
  }
}

// Missing housing radii (e.g. canon-anamorphic-42): the nearest surface above that has one,
// else the nearest below. A warning says so: these are guesses, not prescription data.
void fill_missing_housings(std::vector<FxRow>& rows, DiagnosticEngine& diag) {
  int missing = 0, first_line = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    if (!rows[i].missing_housing) continue;
    if (!missing) first_line = rows[i].line;
    ++missing;
    double h = 0;
    for (size_t j = i; j-- > 0;)
      if (!rows[j].missing_housing) {
        h = rows[j].surface.semi_aperture;
        break;
      }
    if (h == 0)
      for (size_t j = i + 1; j < rows.size(); ++j)
        if (!rows[j].missing_housing) {
          h = rows[j].surface.semi_aperture;
          break;
        }
    rows[i].surface.semi_aperture = h;
  }
  if (missing)
    diag.warning(first_line, 1,
                 std::to_string(missing) + " surface" + (missing > 1 ? "s have" : " has") +
                     " no housing radius; copied from the nearest surface that has one");
}

// The paraxial back focus of the system in front of a `BFL`, one value per zoom position
// (nullopt when the lens is afocal). An anamorphic lens focuses x and y apart: the sensor goes
// to the y focus and a warning says where x focuses.
std::optional<std::vector<double>> back_focus(const LensSystem& lens, const SourceLoc& at, DiagnosticEngine& diag) {
  std::vector<double> t;
  for (int z = 0; z < lens.zoom_count(); ++z) {
    ParaxialData y = paraxial_data(lens, z, Meridian::Y);
    ParaxialData x = paraxial_data(lens, z, Meridian::X);
    if (y.afocal) {
      diag.error(at.line, at.column, "`BFL`: the lens is afocal (no paraxial focus); give the thickness to the sensor",
                 3);
      return std::nullopt;
    }
    t.push_back(y.bfl);
    if (!x.afocal && std::abs(x.bfl - y.bfl) > 1e-6 * std::max(1.0, std::abs(y.bfl)))
      diag.warning(at.line, at.column,
                   "`BFL`: anamorphic focus" +
                       (lens.zoom_count() > 1 ? " at '" + lens.zoom_positions[size_t(z)] + "'" : std::string()) +
                       ": x at " + std::to_string(x.bfl) + " mm, y at " + std::to_string(y.bfl) +
                       " mm; the sensor is placed at the y focus",
                   3);
  }
  return t;
}

// BFL: only as the last thickness, where it becomes the back focus (one value when every
// zoom position has the same).
void resolve_bfl(const std::vector<FxRow>& rows, LensSystem& lens, DiagnosticEngine& diag) {
  for (size_t i = 0; i < rows.size(); ++i) {
    if (!rows[i].bfl) continue;
    const SourceLoc& at = rows[i].locs.thickness;
    if (i + 1 != rows.size()) {
      diag.error(at.line, at.column, "`BFL` is only meaningful as the last thickness (the distance to the focus)", 3);
      continue;
    }
    auto t = back_focus(lens, at, diag);
    if (!t) continue;
    bool same = std::all_of(t->begin(), t->end(), [&](double v) { return v == (*t)[0]; });
    lens.surfaces[i].thickness = same ? std::vector<double>{(*t)[0]} : *t;
  }
}

} // namespace

LensFile import_fx(std::string_view text, const std::string& filename, const LoadOptions& options) {
  check_file_size(filename, text.size());
  DiagnosticEngine diag(filename, text);
  LensFile file;
  LensSystem& lens = file.lens;
  // The lens is named after the file; the source is the first comment line (the patent).
  lens.name = lens_name_from_path(filename);

  // Read the table: directives, comments, surface lines (each may end in `#!aspheric=`, or
  // have it on the next line).
  FxTable table;
  for (const TextLine& tl : split_lines(text)) {
    size_t first = tl.text.find_first_not_of(" \t");
    if (first == std::string_view::npos) continue;
    const std::string_view body = tl.text.substr(first);
    if (body.starts_with("#!scale")) {
      read_scale(body, tl, int(first) + 1, table, diag);
      continue;
    }
    const bool aspheric_line = body.starts_with(kAsphericDirective);
    if (aspheric_line && table.rows.empty()) {
      diag.error(tl.number, int(first) + 1, "`#!aspheric=` before the first surface: it belongs after a surface line",
                 11);
      continue;
    }
    if (!aspheric_line && (body.starts_with("#") || body.starts_with("//"))) {
      read_source_comment(body, table, lens);
      continue;
    }
    AsphericText aspheric;
    const std::vector<Word> w = split_words(strip_comment(tl.text, &aspheric));
    if (!w.empty()) {
      if (int(table.rows.size()) >= kMaxSurfaces) {
        diag.error(tl.number, w[0].column, "too many surfaces (at most " + std::to_string(kMaxSurfaces) + ")");
        break;
      }
      std::optional<FxRow> row = read_surface(FxLine{tl, w, filename, diag}, table);
      if (!row) continue; // its aspheric directive goes with it
      table.rows.push_back(std::move(*row));
    }
    if ((!aspheric.values.empty() || aspheric_line) && !table.rows.empty())
      apply_aspheric(aspheric, tl.number, table.scale, table.rows.back().surface, diag);
  }
  std::vector<FxRow>& rows = table.rows;
  if (rows.empty() && !diag.has_errors())
    diag.error(1, 1, "no surface lines: an .fx table has lines `radius thickness material [nd Vd] housing-radius`");
  diag.throw_if_errors();

  // Complete the rows: zoom positions, housing radii the table left out.
  complete_zoom_positions(table, lens);
  fill_missing_housings(rows, diag);

  // The lens and where each field was written.
  SourceMap map;
  for (FxRow& row : rows) {
    lens.surfaces.push_back(row.surface);
    map.surfaces.push_back(row.locs);
  }
  map.lens = {filename, rows.front().line, 1};

  // Derived geometry: the back focus, then rims that would cross (housing radii in .fx
  // tables are rough: they are always shrunk to where neighbours meet, with a warning).
  resolve_bfl(rows, lens, diag);
  diag.throw_if_errors();
  if (options.repair) repair_apertures(lens, map, diag, "housing radii");
  else repair_crossings(lens, map, diag, "housing radii");
  finish_lens(file, map, diag, options);
  return file;
}

} // namespace polyc::frontend
