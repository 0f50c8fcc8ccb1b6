// libFuzzer entry point for one lens format (POLYC_FUZZ_FORMAT: dsl, fx, dat or zmx): any
// input must either load or throw DiagnosticError — no crash, hang, leak or other exception.
// A loaded lens must also survive printing and re-parsing (the round trip of the library).
#include "frontend/load.h"
#include "frontend/print.h"

#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::string_view format = POLYC_FUZZ_FORMAT;
  polyc::LensFile file;
  try {
    file = polyc::frontend::parse_lens_string(text, "fuzz", format == "dsl" ? "lens" : format);
  } catch (const polyc::DiagnosticError&) {
    return 0;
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
  return 0;
}
