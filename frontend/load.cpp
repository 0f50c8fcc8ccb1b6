// Entry points of the frontend: choose the format, read the file (bounded), dispatch.
#include "frontend/load.h"

#include "frontend/focus.h"
#include "frontend/repair.h"
#include "frontend/text_util.h"
#include "frontend/validate.h"

#include <fstream>
#include <sstream>

namespace polyc::frontend {

std::string format_for_path(std::string_view path) {
  size_t slash = path.find_last_of('/');
  std::string_view name = slash == std::string_view::npos ? path : path.substr(slash + 1);
  size_t dot = name.rfind('.');
  if (dot == std::string_view::npos) return "";
  std::string ext = lower(name.substr(dot + 1));
  if (ext == "lens" || ext == "fx" || ext == "dat" || ext == "zmx") return ext;
  return "";
}

LensFile parse_lens_string(std::string_view text, const std::string& filename, std::string_view format,
                           const LoadOptions& options) {
  std::string fmt = format.empty() ? format_for_path(filename) : lower(format);
  if (fmt.empty() || fmt == "lens") return parse_dsl(text, filename, options);
  if (fmt == "fx") return import_fx(text, filename, options);
  if (fmt == "dat") return import_dat(text, filename, options);
  if (fmt == "zmx") return import_zmx(text, filename, options);
  DiagnosticEngine diag(filename, "");
  diag.error(0, 0, "unknown lens format '" + std::string(format.substr(0, 32)) + "': expected lens, fx, dat or zmx");
  diag.throw_if_errors();
  return {};
}

void check_file_size(const std::string& filename, std::size_t size, std::size_t limit) {
  if (size <= limit) return;
  DiagnosticEngine diag(filename, "");
  diag.error(0, 0, "file too large for a lens (more than " + std::to_string(limit) + " bytes)");
  diag.throw_if_errors();
}

LensFile load_lens(const std::string& path, std::string_view format, const LoadOptions& options) {
  std::string fmt = format.empty() ? format_for_path(path) : lower(format);
  if (format.empty() && fmt.empty()) {
    DiagnosticEngine diag(path, "");
    diag.error(0, 0,
               "cannot tell the lens format from the file name: use the extension .lens, .fx, .dat or .zmx, "
               "or pass --format");
    diag.throw_if_errors();
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    DiagnosticEngine diag(path, "");
    diag.error(0, 0, "cannot open the lens file");
    diag.throw_if_errors();
  }
  std::string text;
  const size_t limit = 2 * kMaxFileBytes + 1; // UTF-16 .zmx files are twice as long
  text.resize(limit);
  in.read(text.data(), std::streamsize(limit));
  text.resize(size_t(in.gcount()));
  check_file_size(path, text.size(), fmt == "zmx" ? 2 * kMaxFileBytes : kMaxFileBytes);
  return parse_lens_string(text, path, fmt, options);
}

void finish_lens(LensFile& file, const SourceMap& map, DiagnosticEngine& diag, const LoadOptions& options,
                 std::optional<double> focus_item, const SourceLoc& focus_loc) {
  if (options.repair) repair_apertures(file.lens, map, diag);
  const std::optional<double> focus = options.focus_mm ? options.focus_mm : focus_item;
  if (focus) {
    const FocusResult r = focus_sensor(file.lens, *focus);
    if (!r.ok) {
      const SourceLoc at = options.focus_mm ? SourceLoc{} : focus_loc; // a flag has no place in the file
      diag.error(at.line, at.column,
                 std::string(options.focus_mm ? "--focus " : "focus ") + format_distance(*focus) + ": " + r.problem);
    }
  }
  validate(file, map, diag, !options.repair);
  diag.throw_if_errors();
  file.warnings = diag.rendered_warnings();
}

} // namespace polyc::frontend
