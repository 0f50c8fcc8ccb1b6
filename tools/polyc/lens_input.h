// Loading the lens a command names, as the pipeline's first stage: warnings and diagnostics
// (file:line:col) to stderr. Header-only, shared by the ray commands and the scene commands.
#pragma once
#include "compiler/driver/driver.h"
#include "frontend/diagnostics.h"

#include <iostream>
#include <optional>
#include <string>

namespace polyc::cli {

// nullopt (the diagnostic printed) when the file cannot be loaded.
inline std::optional<LensFile> load_lens_file(const std::string& path, const std::string& format,
                                              driver::Instrumentation* hook = nullptr) {
  try {
    LensFile file = driver::load(path, format, hook);
    for (const auto& w : file.warnings) std::cerr << w;
    return file;
  } catch (const DiagnosticError& e) {
    std::cerr << e.what();
    return std::nullopt;
  }
}

} // namespace polyc::cli
