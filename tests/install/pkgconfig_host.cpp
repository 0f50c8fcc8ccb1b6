// Built with nothing but `pkg-config --cflags --libs polyc-runtime` (tests/install): the C++
// module loader opens the tessar .so and evaluates the axial ray, which meets the sensor at the
// optical axis. Usage: pkgconfig_host MODULE.so
#include "polyc/module.h"

#include <cmath>
#include <cstdio>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const polyc::runtime::Module m = polyc::runtime::Module::open(argv[1]);
  const polyc_path& image = m.path(POLYC_PATH_IMAGE);
  float zero = 0;
  std::vector<const float*> in(image.num_inputs, &zero);
  std::vector<float> out(image.num_outputs);
  std::vector<float*> outputs;
  for (float& o : out) outputs.push_back(&o);
  m.eval(image, in.data(), outputs.data(), 1);
  const int x = polyc_find_output(&image, POLYC_OUTPUT_X), y = polyc_find_output(&image, POLYC_OUTPUT_Y);
  std::printf("pkgconfig_host: %zu paths; axial ray at (%g, %g) mm\n", m.paths().size(), out[x], out[y]);
  return std::fabs(out[x]) < 1e-6 && std::fabs(out[y]) < 1e-6 ? 0 : 1;
}
