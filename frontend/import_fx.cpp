// Importer for the Hanika .fx lens tables of the polynomial-optics research code:
//   radius thickness material [nd Vd] housing-radius [ignored columns] [#!aspheric=k,A4,A6,A8,A10]
// `iris` is the stop, `cx_` marks a cylinder curved in x (→ SurfaceShape::CylinderY), a/b/c
// thicknesses are zoom positions short/mid/long (a/b: long = short), `BFL` is the paraxial
// back focus, `#!scale s` scales every length after it, |radius| >= 1e4 stands for flat.
#include "frontend/load.h"
#include "frontend/media.h"
#include "frontend/paraxial.h"
#include "frontend/text_util.h"
#include "frontend/validate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace polyc::frontend {
namespace {

constexpr double kFlatRadius = 1e4;  // |radius| at or above this is a plane in .fx files

struct FxRow {
  Surface surface;
  SurfaceFieldLocs locs;
  bool bfl = false;            // thickness is `BFL`
  bool missing_housing = false;
  int line = 0;
  std::vector<std::string> thickness_text;  // for messages
};

// Strips a trailing comment (`#...` other than `#!aspheric=`, or `//...`); returns the
// aspheric directive, if any.
std::string_view strip_comment(std::string_view line, std::string_view* aspheric, int* aspheric_col) {
  *aspheric = {};
  for (size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '#' || (line[i] == '/' && i + 1 < line.size() && line[i + 1] == '/')) {
      std::string_view rest = line.substr(i);
      if (rest.starts_with("#!aspheric=")) {
        std::string_view dir = rest.substr(11);
        size_t end = dir.find_first_of(" \t#");
        *aspheric = dir.substr(0, end);
        *aspheric_col = int(i + 11) + 1;
      }
      return line.substr(0, i);
    }
  }
  return line;
}

}  // namespace

LensFile import_fx(std::string_view text, const std::string& filename) {
  check_file_size(filename, text.size());
  DiagnosticEngine diag(filename, text);
  LensFile file;
  LensSystem& lens = file.lens;
  SourceMap map;
  // The lens is named after the file; the source is the first comment line (the patent).
  lens.name = lens_name_from_path(filename);
  std::vector<FxRow> rows;
  double scale = 1.0;
  int max_positions = 1;
  bool warned_columns = false;
  Medium previous = make_air();
  for (const TextLine& tl : split_lines(text)) {
    std::string_view line = tl.text;
    size_t first = line.find_first_not_of(" \t");
    if (first == std::string_view::npos) continue;
    std::string_view body = line.substr(first);
    if (body.starts_with("#!scale")) {
      auto w = split_words(body.substr(7));
      auto s = w.empty() ? std::nullopt : parse_number(w[0].text);
      if (!s || !(*s > 0) || *s > 1e6)
        diag.error(tl.number, int(first) + 1, "`#!scale` needs a positive factor, e.g. #!scale 0.5", 7);
      else
        scale = *s;
      continue;
    }
    if (body.starts_with("#!aspheric=")) {
      // On its own line: applies to the surface above.
      if (rows.empty()) {
        diag.error(tl.number, int(first) + 1, "`#!aspheric=` before the first surface: it belongs after a surface line", 11);
        continue;
      }
    } else if (body.starts_with("#") || body.starts_with("//")) {
      if (lens.source.empty() && rows.empty() && !body.starts_with("#!") && !body.starts_with("#EFL") &&
          !body.starts_with("#FOV")) {
        std::string_view s = body.substr(body[0] == '#' ? 1 : 2);
        while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '#')) s.remove_prefix(1);
        while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
        lens.source = clean_text(s);
      }
      continue;
    }
    std::string_view aspheric;
    int aspheric_col = 0;
    std::string_view data = strip_comment(line, &aspheric, &aspheric_col);
    std::vector<Word> w = split_words(data);

    if (!w.empty()) {
      if (int(rows.size()) >= kMaxSurfaces) {
        diag.error(tl.number, w[0].column, "too many surfaces (at most " + std::to_string(kMaxSurfaces) + ")");
        break;
      }
      FxRow row;
      row.line = tl.number;
      Surface& s = row.surface;
      s.loc = {filename, tl.number, w[0].column};
      auto col_loc = [&](const Word& word) { return SourceLoc{filename, tl.number, word.column}; };
      auto bad = [&](const Word& word, std::string msg) {
        diag.error(tl.number, word.column, std::move(msg), int(word.text.size()));
      };
      size_t k = 0;
      // radius
      auto r = parse_number(w[k].text);
      row.locs.radius = col_loc(w[k]);
      if (!r) {
        bad(w[k], "expected the radius of curvature (mm) as the first column, found " + quote(w[k].text) +
                      "; a surface line reads: radius thickness material [nd Vd] housing-radius");
        continue;
      }
      if (*r == 0) bad(w[k], "radius 0 is not a surface; .fx files write a plane as a large radius (e.g. 100000)");
      ++k;
      // thickness: t | a/b | a/b/c | BFL
      if (k >= w.size()) { bad(w[k - 1], "missing the thickness column after the radius"); continue; }
      row.locs.thickness = col_loc(w[k]);
      if (iequals(w[k].text, "BFL")) {
        row.bfl = true;
        s.thickness = {0};
      } else {
        std::string_view t = w[k].text;
        bool ok = true;
        while (true) {
          size_t slash = t.find('/');
          auto v = parse_number(t.substr(0, slash));
          if (!v) { ok = false; break; }
          s.thickness.push_back(*v * scale);
          if (slash == std::string_view::npos) break;
          t.remove_prefix(slash + 1);
          if (s.thickness.size() >= 3) { ok = false; break; }
        }
        if (!ok) {
          bad(w[k], "expected the thickness (mm): a number, short/mid[/long] zoom values like 8.78/26.15/32.85, or BFL; found " +
                        quote(w[k].text));
          continue;
        }
        max_positions = std::max(max_positions, int(s.thickness.size()));
      }
      ++k;
      // material
      if (k >= w.size()) { bad(w[k - 1], "missing the material column (air, iris, or a glass name followed by nd Vd)"); continue; }
      std::string_view mat = w[k].text;
      row.locs.medium = col_loc(w[k]);
      bool cylinder = false;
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
        s.medium = previous;
      } else {
        auto nd = k < w.size() ? parse_number(w[k].text) : std::nullopt;
        auto vd = k + 1 < w.size() ? parse_number(w[k + 1].text) : std::nullopt;
        if (!nd || !vd) {
          const Word& at = k < w.size() ? (nd ? w[std::min(k + 1, w.size() - 1)] : w[k]) : mat_word;
          bad(at, "glass " + quote(mat) + " must be followed by its nd and Vd, e.g. " + std::string(mat) + " 1.691 54.8");
          continue;
        }
        s.medium = make_abbe(*nd, *vd, iequals(mat, "abbe") ? "" : clean_text(mat, 64));
        k += 2;
      }
      previous = s.medium;
      // housing radius (clear semi-aperture)
      if (k < w.size()) {
        row.locs.semi_aperture = col_loc(w[k]);
        auto h = parse_number(w[k].text);
        if (!h) {
          bad(w[k], "expected the housing radius (clear semi-aperture, mm), found " + quote(w[k].text));
          continue;
        }
        s.semi_aperture = *h * scale;
        ++k;
        if (k < w.size() && !warned_columns) {
          diag.warning(tl.number, w[k].column, "columns after the housing radius are ignored", int(w[k].text.size()));
          warned_columns = true;
        }
      } else {
        row.missing_housing = true;
      }
      // shape
      s.radius = *r * scale;
      if (std::abs(*r) >= kFlatRadius) {
        s.shape = SurfaceShape::Flat;
        s.radius = 0;
      } else {
        s.shape = cylinder ? SurfaceShape::CylinderY : SurfaceShape::Spherical;
      }
      rows.push_back(std::move(row));
    }
    // #!aspheric=k,A4,A6,A8,A10 (same line or the next)
    if (!aspheric.empty() || body.starts_with("#!aspheric=")) {
      if (aspheric.empty() && body.starts_with("#!aspheric=")) {
        std::string_view dummy;
        strip_comment(line, &dummy, &aspheric_col);
        aspheric = dummy;
      }
      if (rows.empty()) continue;
      Surface& s = rows.back().surface;
      std::vector<double> v;
      std::string_view a = aspheric;
      bool ok = true;
      while (ok && !a.empty() && v.size() < 6) {
        size_t comma = a.find(',');
        auto x = parse_number(a.substr(0, comma));
        if (!x) ok = false;
        else v.push_back(*x);
        if (comma == std::string_view::npos) break;
        a.remove_prefix(comma + 1);
      }
      if (!ok || v.size() != 5) {
        diag.error(tl.number, aspheric_col, "`#!aspheric=` needs five comma-separated numbers: k,A4,A6,A8,A10", 11);
        continue;
      }
      if (s.shape == SurfaceShape::CylinderY) {
        diag.error(tl.number, aspheric_col, "a cx_ cylinder cannot also be aspheric");
        continue;
      }
      s.shape = SurfaceShape::Asphere;
      s.asphere.conic = v[0];
      // A_2k scales as length^(1-2k) under `#!scale`.
      for (int i = 0; i < 4; ++i) s.asphere.a[size_t(i)] = v[size_t(i) + 1] * std::pow(scale, -(2 * i + 3));
    }
  }
  if (rows.empty() && !diag.has_errors())
    diag.error(1, 1, "no surface lines: an .fx table has lines `radius thickness material [nd Vd] housing-radius`");
  diag.throw_if_errors();

  // Zoom positions: short/mid/long; two values mean long = short (the format's rule).
  if (max_positions > 1) lens.zoom_positions = {"short", "mid", "long"};
  for (FxRow& row : rows) {
    auto& t = row.surface.thickness;
    if (max_positions > 1 && t.size() == 2) t.push_back(t[0]);
  }

  // Missing housing radii (e.g. canon-anamorphic-42): the nearest surface above that has one,
  // else the nearest below. A warning says so: these are guesses, not prescription data.
  {
    int missing = 0, first_line = 0;
    for (size_t i = 0; i < rows.size(); ++i) {
      if (!rows[i].missing_housing) continue;
      if (!missing) first_line = rows[i].line;
      ++missing;
      double h = 0;
      for (size_t j = i; j-- > 0;)
        if (!rows[j].missing_housing) { h = rows[j].surface.semi_aperture; break; }
      if (h == 0)
        for (size_t j = i + 1; j < rows.size(); ++j)
          if (!rows[j].missing_housing) { h = rows[j].surface.semi_aperture; break; }
      rows[i].surface.semi_aperture = h;
    }
    if (missing)
      diag.warning(first_line, 1, std::to_string(missing) + " surface" + (missing > 1 ? "s have" : " has") +
                                      " no housing radius; copied from the nearest surface that has one");
  }

  for (FxRow& row : rows) {
    lens.surfaces.push_back(row.surface);
    map.surfaces.push_back(row.locs);
  }
  map.lens = {filename, rows.front().line, 1};

  // BFL: the paraxial back focus of the system in front of it, per zoom position.
  for (size_t i = 0; i < rows.size(); ++i) {
    if (!rows[i].bfl) continue;
    if (i + 1 != rows.size()) {
      diag.error(rows[i].locs.thickness.line, rows[i].locs.thickness.column,
                 "`BFL` is only meaningful as the last thickness (the distance to the focus)", 3);
      continue;
    }
    std::vector<double> t;
    for (int z = 0; z < lens.zoom_count(); ++z) {
      ParaxialData y = paraxial_data(lens, z, Meridian::Y);
      ParaxialData x = paraxial_data(lens, z, Meridian::X);
      if (y.afocal) {
        diag.error(rows[i].locs.thickness.line, rows[i].locs.thickness.column,
                   "`BFL`: the lens is afocal (no paraxial focus); give the thickness to the sensor", 3);
        break;
      }
      t.push_back(y.bfl);
      if (!x.afocal && std::abs(x.bfl - y.bfl) > 1e-6 * std::max(1.0, std::abs(y.bfl)))
        diag.warning(rows[i].locs.thickness.line, rows[i].locs.thickness.column,
                     "`BFL`: anamorphic focus" +
                         (lens.zoom_count() > 1 ? " at '" + lens.zoom_positions[size_t(z)] + "'" : std::string()) +
                         ": x at " + std::to_string(x.bfl) + " mm, y at " + std::to_string(y.bfl) +
                         " mm; the sensor is placed at the y focus",
                     3);
    }
    if (int(t.size()) == lens.zoom_count()) {
      bool same = std::all_of(t.begin(), t.end(), [&](double v) { return v == t[0]; });
      lens.surfaces[i].thickness = same ? std::vector<double>{t[0]} : t;
    }
  }
  // Housing radii in .fx tables are rough: where two neighbours would cross at their rims,
  // shrink the semi-apertures to the height where they meet (a warning says by how much).
  if (!diag.has_errors()) {
    for (size_t i = 0; i + 1 < lens.surfaces.size(); ++i) {
      Surface& a = lens.surfaces[i];
      Surface& b = lens.surfaces[i + 1];
      if (!(a.semi_aperture > 0 && b.semi_aperture > 0)) continue;
      bool crosses = false;
      for (int z = 0; z < lens.zoom_count(); ++z)
        if (a.thickness_at(z) >= 0 && minimum_gap(lens, int(i), z) < 0) crosses = true;
      if (!crosses) continue;
      const double h = overlap_free_height(lens, int(i));
      if (!(h > 0)) continue;  // validate() reports it
      const double old_a = a.semi_aperture, old_b = b.semi_aperture;
      a.semi_aperture = std::min(a.semi_aperture, h);
      b.semi_aperture = std::min(b.semi_aperture, h);
      const SourceLoc& l = map.surfaces[i].thickness;
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "surfaces %zu and %zu cross at their housing radii (%g and %g mm); semi-apertures reduced to "
                    "%g mm, where they meet",
                    i + 1, i + 2, old_a, old_b, h);
      diag.warning(l.line, l.column, buf);
    }
  }
  if (!diag.has_errors()) validate(file, map, diag);
  diag.throw_if_errors();
  file.warnings = diag.rendered_warnings();
  return file;
}

}  // namespace polyc::frontend
