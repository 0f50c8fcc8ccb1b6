// libFuzzer entry point for the polynomial-system CSV that `polyc compile --from-poly` reads: any
// input must either load or throw std::runtime_error naming file:line — no crash, hang or leak.
// What loads must write and read back to the same systems, and evaluate without faults.
#include "compiler/poly/poly_system.h"
#include "compiler/poly/print.h"

#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::vector<polyc::poly::PolySystem> systems;
  try {
    systems = polyc::poly::read_csv(in, "fuzz.csv");
  } catch (const std::runtime_error&) {
    return 0;
  }
  std::ostringstream out;
  polyc::poly::write_csv(out, systems);
  std::istringstream again(out.str());
  std::vector<polyc::poly::PolySystem> back;
  try {
    back = polyc::poly::read_csv(again, "written.csv");
  } catch (const std::runtime_error&) {
    std::abort(); // written output that does not read back: a writer bug
  }
  if (back.size() != systems.size()) std::abort();
  for (std::size_t s = 0; s < systems.size(); ++s) {
    const polyc::poly::PolySystem& a = systems[s];
    const polyc::poly::PolySystem& b = back[s];
    if (a.name != b.name || a.outputs.size() != b.outputs.size() || a.inputs.size() != b.inputs.size()) std::abort();
    for (std::size_t v = 0; v < a.inputs.size(); ++v)
      if (a.inputs[v].offset != b.inputs[v].offset || a.inputs[v].scale != b.inputs[v].scale) std::abort();
    for (std::size_t o = 0; o < a.outputs.size(); ++o)
      if (a.outputs[o].terms.size() != b.outputs[o].terms.size()) std::abort();
    std::vector<double> point(a.inputs.size(), 0.5), values(a.outputs.size());
    polyc::poly::evaluate(a, point.data(), values.data());
    (void)polyc::poly::to_text(a);
  }
  std::ostringstream json;
  polyc::poly::write_json(json, systems);
  return 0;
}
