// Loading a lens: the .lens DSL, or an imported Hanika .fx, pbrt-v4 .dat or Zemax .zmx file.
// Every loader returns a validated LensFile or throws polyc::DiagnosticError.
#pragma once

#include "frontend/diagnostics.h"
#include "frontend/lens_system.h"

#include <string>
#include <string_view>

namespace polyc::frontend {

// Input size limits: no input may hang or exhaust memory.
inline constexpr std::size_t kMaxFileBytes = 4u << 20; // 4 MiB
inline constexpr int kMaxSurfaces = 512;
inline constexpr int kMaxZoomPositions = 64;

// Throws DiagnosticError "file too large" (at the file, no position) when `size` > `limit` bytes.
void check_file_size(const std::string& filename, std::size_t size, std::size_t limit = kMaxFileBytes);

// format: "lens", "fx", "dat", "zmx", or "" to choose by the file's extension.
LensFile load_lens(const std::string& path, std::string_view format = "");

// The same from text in memory (tests, fuzzers). `filename` is used in messages and, when
// format is "", to choose the format by extension (no extension: the DSL).
LensFile parse_lens_string(std::string_view text, const std::string& filename = "<input>",
                           std::string_view format = "");

// The individual front ends (text → validated LensFile).
LensFile parse_dsl(std::string_view text, const std::string& filename);
LensFile import_fx(std::string_view text, const std::string& filename);
LensFile import_dat(std::string_view text, const std::string& filename);
LensFile import_zmx(std::string_view bytes, const std::string& filename); // ASCII or UTF-16

// "lens" | "fx" | "dat" | "zmx" for a path, or "" when the extension is unknown.
std::string format_for_path(std::string_view path);

} // namespace polyc::frontend
