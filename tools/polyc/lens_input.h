// Loading the lens a command names, as the pipeline's first stage: warnings and diagnostics
// (file:line:col) to stderr. Header-only, shared by the ray commands and the scene commands.
#pragma once
#include "compiler/driver/driver.h"
#include "frontend/diagnostics.h"
#include "frontend/focus.h"
#include "frontend/load.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

namespace polyc::cli {

// "1um", "0.5 mm", "2 m", "200nm" → mm (a bare number is mm); throws std::invalid_argument
// naming the accepted units. `what` names the quantity in the message for a value <= 0.
inline double parse_length_mm(const std::string& text, const std::string& what = "the error bound") {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    throw std::invalid_argument("'" + text + "' is not a length: write e.g. 1um, 0.01mm, 2m or 500nm");
  }
  std::string unit = text.substr(used);
  while (!unit.empty() && unit.front() == ' ') unit.erase(unit.begin());
  double scale = 0;
  if (unit == "mm" || unit.empty()) scale = 1;
  else if (unit == "um" || unit == "µm") scale = 1e-3;
  else if (unit == "nm") scale = 1e-6;
  else if (unit == "cm") scale = 10;
  else if (unit == "m") scale = 1000;
  else if (unit == "in") scale = 25.4;
  else throw std::invalid_argument("unknown length unit '" + unit + "' in '" + text + "': use mm, cm, m, in, um or nm");
  if (!(value > 0) || !std::isfinite(value))
    throw std::invalid_argument(what + " must be positive, got '" + text + "'");
  return value * scale;
}

// --focus infinity | DISTANCE: the object distance in mm (+infinity for "infinity" / "inf").
inline double parse_focus_mm(const std::string& text) { return frontend::parse_focus_distance(text); }

// --repair and --focus, for every command that loads a lens.
struct LoadFlags {
  bool repair = false;
  std::string focus;

  frontend::LoadOptions options() const {
    frontend::LoadOptions o;
    o.repair = repair;
    if (!focus.empty()) o.focus_mm = parse_focus_mm(focus); // checked when the flag was read
    return o;
  }
};

inline void add_load_options(CLI::App& sub, LoadFlags& o) {
  sub.add_flag("--repair", o.repair,
               "clamp semi-apertures the geometry cannot have (beyond |R|, surfaces crossing at their rims) to what it "
               "allows, with a warning per surface, instead of refusing the lens");
  sub.add_option("--focus", o.focus,
                 "place the sensor at the paraxial image of an object at this distance in front of the first vertex: "
                 "infinity, or a length (2m, 1500mm; a bare number is mm)")
      ->check([](const std::string& s) {
        try {
          parse_focus_mm(s);
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      });
}

// nullopt (the diagnostic printed) when the file cannot be loaded.
inline std::optional<LensFile> load_lens_file(const std::string& path, const std::string& format,
                                              driver::Instrumentation* hook = nullptr, const LoadFlags& flags = {}) {
  try {
    LensFile file = driver::load(path, format, hook, flags.options());
    for (const auto& w : file.warnings) std::cerr << w;
    return file;
  } catch (const DiagnosticError& e) {
    std::cerr << e.what();
    return std::nullopt;
  }
}

} // namespace polyc::cli
