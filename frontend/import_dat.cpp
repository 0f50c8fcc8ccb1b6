// Importer for pbrt-v4 RealisticCamera lens tables (.dat): one interface per line,
//   curvature-radius thickness eta aperture-diameter   (mm; '#' comments)
// radius 0 is the aperture stop; eta is the index after the interface (0 or 1 = air);
// the last thickness is the distance to the film as written (a warning says so; --focus
// places the sensor instead).
#include "frontend/load.h"
#include "frontend/media.h"
#include "frontend/print.h"
#include "frontend/text_util.h"
#include "frontend/validate.h"

namespace polyc::frontend {

LensFile import_dat(std::string_view text, const std::string& filename, const LoadOptions& options) {
  check_file_size(filename, text.size());
  DiagnosticEngine diag(filename, text);
  LensFile file;
  LensSystem& lens = file.lens;
  SourceMap map;
  lens.name = lens_name_from_path(filename);
  Medium previous = make_air();
  for (const TextLine& tl : split_lines(text)) {
    std::string_view line = tl.text;
    size_t hash = line.find('#');
    if (hash != std::string_view::npos) {
      if (lens.source.empty() && lens.surfaces.empty()) {
        std::string_view s = line.substr(hash + 1);
        while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
        while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
        lens.source = clean_text(s);
      }
      line = line.substr(0, hash);
    }
    std::vector<Word> w = split_words(line);
    if (w.empty()) continue;
    if (int(lens.surfaces.size()) >= kMaxSurfaces) {
      diag.error(tl.number, w[0].column, "too many surfaces (at most " + std::to_string(kMaxSurfaces) + ")");
      break;
    }
    static const char* kColumns[] = {"curvature radius (mm)", "thickness (mm)", "index of refraction (eta)",
                                     "aperture diameter (mm)"};
    double v[4] = {};
    bool ok = true;
    for (size_t k = 0; k < 4; ++k) {
      if (k >= w.size()) {
        const Word& last = w.back();
        diag.error(tl.number, last.column + int(last.text.size()),
                   std::string("missing column ") + std::to_string(k + 1) + ", the " + kColumns[k] +
                       "; a pbrt lens line reads: radius thickness eta aperture-diameter");
        ok = false;
        break;
      }
      auto x = parse_number(w[k].text);
      if (!x) {
        diag.error(tl.number, w[k].column, std::string("expected the ") + kColumns[k] + ", found " + quote(w[k].text),
                   int(w[k].text.size()));
        ok = false;
        break;
      }
      v[k] = *x;
    }
    if (ok && w.size() > 4)
      diag.error(tl.number, w[4].column, "extra column: a pbrt lens line has exactly four numbers",
                 int(w[4].text.size()));
    if (!ok) continue;
    Surface s;
    s.loc = {filename, tl.number, w[0].column};
    SurfaceFieldLocs f{{filename, tl.number, w[0].column},
                       {filename, tl.number, w[1].column},
                       {filename, tl.number, w[2].column},
                       {filename, tl.number, w[3].column}};
    s.thickness = {v[1]};
    s.semi_aperture = v[3] / 2;
    if (v[0] == 0) {
      s.shape = SurfaceShape::Flat;
      s.is_stop = true;
      // The stop line's eta is 0 in pbrt's files: the medium does not change there.
      s.medium = (v[2] == 0 || v[2] == previous.nd()) ? previous : make_constant(v[2]);
    } else {
      s.shape = SurfaceShape::Spherical;
      s.radius = v[0];
      s.medium = (v[2] == 0 || v[2] == 1) ? make_air() : make_constant(v[2]);
    }
    previous = s.medium;
    lens.surfaces.push_back(s);
    map.surfaces.push_back(f);
  }
  if (lens.surfaces.empty() && !diag.has_errors())
    diag.error(1, 1, "no lens lines: a pbrt .dat file has lines `radius thickness eta aperture-diameter`");
  diag.throw_if_errors();
  map.lens = lens.surfaces.front().loc;
  // pbrt focuses the film itself; the file's last thickness is only where its table ends.
  if (!options.focus_mm) {
    const SourceLoc& at = map.surfaces.back().thickness;
    diag.warning(at.line, at.column,
                 "the sensor is placed " + format_number(lens.surfaces.back().thickness_at(0)) +
                     " mm behind the last surface, the file's last thickness (pbrt focuses the film itself): "
                     "pass --focus infinity or --focus DISTANCE to put it at the paraxial image");
  }
  finish_lens(file, map, diag, options);
  return file;
}

} // namespace polyc::frontend
