// Helpers for the frontend tests: reading project test data, catching diagnostics.
#pragma once

#include "frontend/load.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace polyc::test {

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in.good());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The rendered diagnostics of a parse that must fail ("" if it did not fail).
inline std::string errors_of(const std::string& text, const std::string& name = "t.lens") {
  try {
    frontend::parse_lens_string(text, name);
  } catch (const DiagnosticError& e) {
    return e.what();
  }
  return "";
}

} // namespace polyc::test
