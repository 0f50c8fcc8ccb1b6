// Loading a lens: the .lens DSL, or an imported Hanika .fx, pbrt-v4 .dat or Zemax .zmx file.
// Every loader returns a validated LensFile or throws polyc::DiagnosticError.
#pragma once

#include "frontend/diagnostics.h"
#include "frontend/lens_system.h"

#include <optional>
#include <string>
#include <string_view>

namespace polyc::frontend {

// Input size limits: no input may hang or exhaust memory.
inline constexpr std::size_t kMaxFileBytes = 4u << 20; // 4 MiB
inline constexpr int kMaxSurfaces = 512;
inline constexpr int kMaxZoomPositions = 64;

// Throws DiagnosticError "file too large" (at the file, no position) when `size` > `limit` bytes.
void check_file_size(const std::string& filename, std::size_t size, std::size_t limit = kMaxFileBytes);

// What the user asks of a load besides the file (`polyc --repair`, `--focus`).
struct LoadOptions {
  // Clamp semi-apertures to what the geometry allows (beyond |R|, surfaces that cross at their
  // rims), one warning per change (frontend/repair.h), instead of refusing the lens.
  bool repair = false;
  // Place the sensor at the paraxial image of an object this far in front of the first vertex
  // (mm; +infinity: an object at infinity), replacing the file's own sensor distance
  // (frontend/focus.h). Overrides a DSL `focus` item.
  std::optional<double> focus_mm;
};

// format: "lens", "fx", "dat", "zmx", or "" to choose by the file's extension.
LensFile load_lens(const std::string& path, std::string_view format = "", const LoadOptions& options = {});

// The same from text in memory (tests, fuzzers). `filename` is used in messages and, when
// format is "", to choose the format by extension (no extension: the DSL).
LensFile parse_lens_string(std::string_view text, const std::string& filename = "<input>", std::string_view format = "",
                           const LoadOptions& options = {});

// The individual front ends (text → validated LensFile).
LensFile parse_dsl(std::string_view text, const std::string& filename, const LoadOptions& options = {});
LensFile import_fx(std::string_view text, const std::string& filename, const LoadOptions& options = {});
LensFile import_dat(std::string_view text, const std::string& filename, const LoadOptions& options = {});
LensFile import_zmx(std::string_view bytes, const std::string& filename,
                    const LoadOptions& options = {}); // ASCII or UTF-16

// What every front end does last, once its surfaces are read without errors: repair (when
// asked), focus (options.focus_mm, else `focus_item` of the file, located at `focus_loc`),
// validate, then throw the errors or keep the warnings in file.warnings.
struct SourceMap;
void finish_lens(LensFile& file, const SourceMap& map, DiagnosticEngine& diag, const LoadOptions& options,
                 std::optional<double> focus_item = std::nullopt, const SourceLoc& focus_loc = {});

// "lens" | "fx" | "dat" | "zmx" for a path, or "" when the extension is unknown.
std::string format_for_path(std::string_view path);

} // namespace polyc::frontend
