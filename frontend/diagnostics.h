// Diagnostics of the frontend: FILE:LINE:COL messages with the source line and a caret,
// collected so that one run can report several errors (DiagnosticError carries them all).
#pragma once

#include "frontend/lens_system.h"

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace polyc {

struct Diagnostic {
  enum class Severity { Error, Warning, Note };
  Severity severity = Severity::Error;
  SourceLoc loc;
  std::string message;
  int length = 1; // characters the caret marks (~ after the ^)
};

// Collects diagnostics for one source text; renders them as
//   FILE:LINE:COL: error: message
//     <source line>
//         ^~~~
class DiagnosticEngine {
public:
  DiagnosticEngine(std::string file, std::string_view text) : file_(std::move(file)), text_(text) {}
  const std::string& file() const { return file_; }
  void error(int line, int column, std::string message, int length = 1);
  void warning(int line, int column, std::string message, int length = 1);
  void note(int line, int column, std::string message, int length = 1);
  void add(Diagnostic d);
  bool has_errors() const { return errors_ > 0; }
  int error_count() const { return errors_; }
  const std::vector<Diagnostic>& diagnostics() const { return diags_; }
  std::string render(const Diagnostic& d) const;
  std::string render_all() const;
  std::vector<std::string> rendered_warnings() const;
  // Throws DiagnosticError with everything collected so far, if any error was reported.
  void throw_if_errors() const;
  // Past this many errors the input is hopeless; further errors are dropped.
  static constexpr int kMaxErrors = 20;

private:
  std::string file_;
  std::string_view text_; // the source, for echoing lines (must outlive the engine)
  std::vector<Diagnostic> diags_;
  int errors_ = 0;
};

// Thrown by every frontend entry point on malformed input; what() is the full rendered text.
class DiagnosticError : public std::runtime_error {
public:
  DiagnosticError(std::string rendered, std::vector<Diagnostic> diagnostics)
      : std::runtime_error(std::move(rendered)), diagnostics_(std::move(diagnostics)) {}
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

private:
  std::vector<Diagnostic> diagnostics_;
};

} // namespace polyc
