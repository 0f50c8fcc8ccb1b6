// libFuzzer entry point for one lens format (POLYC_FUZZ_FORMAT: dsl, fx, dat or zmx): any
// input must either load or throw DiagnosticError — no crash, hang, leak or other exception.
// A loaded lens must also survive printing and re-parsing (the round trip of the library).
// Each input is loaded twice: as given, and with --repair and a --focus distance chosen by its
// length (infinity or a finite object), whose result must round-trip too.
#include "frontend/load.h"
#include "frontend/print.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

namespace {

void load_and_round_trip(std::string_view text, const polyc::frontend::LoadOptions& options) {
  const std::string_view format = POLYC_FUZZ_FORMAT;
  polyc::LensFile file;
  try {
    file = polyc::frontend::parse_lens_string(text, "fuzz", format == "dsl" ? "lens" : format, options);
  } catch (const polyc::DiagnosticError&) {
    return;
  }
  // Whatever loads prints as the DSL and reads back as the same lens.
  const std::string printed = polyc::frontend::print_lens(file);
  polyc::LensFile again;
  try {
    again = polyc::frontend::parse_lens_string(printed, "printed.lens", "lens");
  } catch (const polyc::DiagnosticError&) {
    std::abort(); // printed output that does not parse: a printer or validator bug
  }
  if (!(again.lens == file.lens) || !(again.scene == file.scene)) std::abort();
  (void)polyc::frontend::print_lens_normalized(file);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  load_and_round_trip(text, {});
  polyc::frontend::LoadOptions repair;
  repair.repair = true;
  repair.focus_mm = size % 2 ? INFINITY : 1000.0 + double(size);
  load_and_round_trip(text, repair);
  return 0;
}
