// flarediff: compare two flare renders (OpenEXR): relative L1 difference at full resolution and
// after binning (which averages out sampling noise), and the ratio of their total energies.
#include "runtime/flare/film.h"
#include "runtime/flare/image_io.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

using namespace polyc::flare;

namespace {
Image bin(const Image& im, int f) {
  Image out((im.width() + f - 1) / f, (im.height() + f - 1) / f);
  for (int j = 0; j < im.height(); ++j)
    for (int i = 0; i < im.width(); ++i)
      for (int c = 0; c < 3; ++c) out.pixel(i / f, j / f)[c] += im.pixel(i, j)[c];
  return out;
}
double luminance_sum(const Image& im) {
  const auto s = im.sum();
  return 0.2126 * s[0] + 0.7152 * s[1] + 0.0722 * s[2];
}
} // namespace

int main(int argc, char** argv) {
  CLI::App app{"flarediff: relative L1 difference of two flare renders (B is the reference)", "flarediff"};
  std::string a, b;
  std::vector<int> bins = {1, 4, 16};
  app.add_option("A", a, "test image (OpenEXR)")->required();
  app.add_option("B", b, "reference image (OpenEXR)")->required();
  app.add_option("--bin", bins, "bin sizes to report (pixels)")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    const Image ia = read_exr(a), ib = read_exr(b);
    std::printf("energy ratio A/B (luminance): %.5f\n", luminance_sum(ia) / luminance_sum(ib));
    for (int f : bins) {
      if (f < 1) throw std::invalid_argument("--bin must be >= 1");
      std::printf("relative L1 at %2d px bins: %.5f\n", f,
                  relative_l1(f == 1 ? ia : bin(ia, f), f == 1 ? ib : bin(ib, f)));
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "flarediff: error: " << e.what() << "\n";
    return 1;
  }
}
