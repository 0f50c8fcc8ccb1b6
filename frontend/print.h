// Printing a LensFile back as the .lens DSL: print_lens writes the lens as a user would
// (round trip: parse(print_lens(f)) == f), print_lens_normalized adds every default and the
// derived data (z positions, index at d) as comments — the `--emit=lens` dump.
#pragma once

#include "frontend/lens_system.h"

#include <string>

namespace polyc::frontend {

struct PrintOptions {
  bool normalized = false; // all defaults explicit + derived data comments
  bool with_scene = true;  // print the scene block (always printed when normalized)
};

std::string print_lens(const LensFile& file, const PrintOptions& options = {});
inline std::string print_lens_normalized(const LensFile& file) {
  return print_lens(file, PrintOptions{.normalized = true, .with_scene = true});
}

// Shortest text that reads back to the same double (used for every number we print).
std::string format_number(double v);

} // namespace polyc::frontend
