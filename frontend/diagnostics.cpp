// Rendering of frontend diagnostics (clang style: location, severity, message, line, caret).
#include "frontend/diagnostics.h"

#include <algorithm>

namespace polyc {
namespace {

const char* severity_name(Diagnostic::Severity s) {
  switch (s) {
  case Diagnostic::Severity::Error: return "error";
  case Diagnostic::Severity::Warning: return "warning";
  case Diagnostic::Severity::Note: return "note";
  }
  return "error";
}

// The text of 1-based line `n`, without its line break.
std::string_view source_line(std::string_view text, int n) {
  size_t pos = 0;
  for (int i = 1; i < n; ++i) {
    size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) return {};
    pos = nl + 1;
  }
  size_t end = text.find('\n', pos);
  std::string_view line = text.substr(pos, end == std::string_view::npos ? text.size() - pos : end - pos);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

} // namespace

void DiagnosticEngine::add(Diagnostic d) {
  if (d.severity == Diagnostic::Severity::Error) {
    if (errors_ >= kMaxErrors) return;
    ++errors_;
  }
  if (diags_.size() > 4 * kMaxErrors) return; // warnings are bounded too
  if (d.loc.file.empty()) d.loc.file = file_;
  diags_.push_back(std::move(d));
}

void DiagnosticEngine::error(int line, int column, std::string message, int length) {
  add({Diagnostic::Severity::Error, {file_, line, column}, std::move(message), length});
}
void DiagnosticEngine::warning(int line, int column, std::string message, int length) {
  add({Diagnostic::Severity::Warning, {file_, line, column}, std::move(message), length});
}
void DiagnosticEngine::note(int line, int column, std::string message, int length) {
  add({Diagnostic::Severity::Note, {file_, line, column}, std::move(message), length});
}

std::string DiagnosticEngine::render(const Diagnostic& d) const {
  std::string out = d.loc.file.empty() ? file_ : d.loc.file;
  if (d.loc.line > 0) {
    out += ":" + std::to_string(d.loc.line);
    if (d.loc.column > 0) out += ":" + std::to_string(d.loc.column);
  }
  out += ": ";
  out += severity_name(d.severity);
  out += ": " + d.message + "\n";
  if (d.loc.line > 0 && (d.loc.file.empty() || d.loc.file == file_)) {
    std::string_view line = source_line(text_, d.loc.line);
    // Long lines are cut: the echo is for orientation, not a copy of the input.
    constexpr size_t kMaxEcho = 200;
    std::string shown;
    for (char c : line.substr(0, kMaxEcho))
      shown += (c == '\t') ? ' ' : (static_cast<unsigned char>(c) < 0x20 ? '?' : c);
    out += "  " + shown + "\n";
    if (d.loc.column > 0 && size_t(d.loc.column) <= shown.size() + 1) {
      out += "  " + std::string(size_t(d.loc.column - 1), ' ') + "^";
      int tilde = std::min<int>(d.length - 1, int(shown.size()) - d.loc.column);
      if (tilde > 0) out += std::string(size_t(tilde), '~');
      out += "\n";
    }
  }
  return out;
}

std::string DiagnosticEngine::render_all() const {
  std::string out;
  for (const auto& d : diags_) out += render(d);
  if (errors_ > 0)
    out += std::to_string(errors_) + (errors_ == 1 ? " error" : " errors") +
           (errors_ >= kMaxErrors ? " (stopped counting)" : "") + " generated.\n";
  return out;
}

std::vector<std::string> DiagnosticEngine::rendered_warnings() const {
  std::vector<std::string> out;
  for (const auto& d : diags_)
    if (d.severity != Diagnostic::Severity::Error) out.push_back(render(d));
  return out;
}

void DiagnosticEngine::throw_if_errors() const {
  if (errors_ > 0) throw DiagnosticError(render_all(), diags_);
}

} // namespace polyc
