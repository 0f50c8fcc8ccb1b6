// OpenEXR round trip with metadata (half and float) and the PNG preview.
#include "runtime/flare/image_io.h"

#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace polyc::flare;

namespace {
std::string temp_path(const char* name) { return (std::filesystem::temp_directory_path() / name).string(); }
Image gradient(int w, int h) {
  Image im(w, h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      double* p = im.pixel(i, j);
      p[0] = 1e-6 * (i + 1), p[1] = 0.25 * j, p[2] = (i == 3 && j == 2) ? 1e4 : 0.0;
    }
  return im;
}
} // namespace

TEST_CASE("EXR float round trip keeps values and string attributes", "[exr]") {
  const Image im = gradient(13, 7);
  const std::string path = temp_path("polyc_flare_test_float.exr");
  write_exr(path, im, {{"lens", "tessar.lens"}, {"samples", "1024"}}, ExrPixelType::Float);
  std::map<std::string, std::string> meta;
  const Image back = read_exr(path, &meta);
  REQUIRE(back.width() == 13);
  REQUIRE(back.height() == 7);
  CHECK(meta["lens"] == "tessar.lens");
  CHECK(meta["samples"] == "1024");
  for (std::size_t k = 0; k < im.data().size(); ++k) REQUIRE(back.data()[k] == Approx(im.data()[k]).epsilon(1e-7));
  std::remove(path.c_str());
}

TEST_CASE("EXR half round trip is within half precision", "[exr]") {
  const Image im = gradient(9, 5);
  const std::string path = temp_path("polyc_flare_test_half.exr");
  write_exr(path, im, {}, ExrPixelType::Half);
  const Image back = read_exr(path);
  for (std::size_t k = 0; k < im.data().size(); ++k)
    if (im.data()[k] > 1e-4) REQUIRE(back.data()[k] == Approx(im.data()[k]).epsilon(1e-3));
  std::remove(path.c_str());
}

TEST_CASE("Unwritable paths are errors that name the file", "[exr]") {
  CHECK_THROWS_WITH(write_exr("/nonexistent-dir/x.exr", gradient(2, 2), {}), Catch::Contains("/nonexistent-dir/x.exr"));
  CHECK_THROWS_WITH(read_exr("/nonexistent-dir/x.exr"), Catch::Contains("cannot read"));
  CHECK_THROWS_WITH(write_png_preview("/nonexistent-dir/x.png", gradient(2, 2)),
                    Catch::Contains("/nonexistent-dir/x.png"));
}

TEST_CASE("PNG preview: signature, size and the automatic exposure", "[png]") {
  const Image im = gradient(16, 8);
  const std::string path = temp_path("polyc_flare_test.png");
  write_png_preview(path, im);
  std::ifstream f(path, std::ios::binary);
  unsigned char head[24] = {};
  f.read(reinterpret_cast<char*>(head), 24);
  CHECK(head[0] == 0x89);
  CHECK(head[1] == 'P');
  CHECK(head[2] == 'N');
  CHECK(head[3] == 'G');
  // IHDR width and height, big endian.
  CHECK((head[16] << 24 | head[17] << 16 | head[18] << 8 | head[19]) == 16);
  CHECK((head[20] << 24 | head[21] << 16 | head[22] << 8 | head[23]) == 8);
  std::remove(path.c_str());
  // A single hot pixel above the 99.9th percentile does not set the exposure: the key maps the
  // second brightest of 128 pixels (luminance 0.7152 · 1.75) to 1.
  ToneMap tone;
  CHECK(tone_map_scale(im, tone) == Approx(1.0 / (0.7152 * 1.75)).epsilon(1e-5));
  tone.automatic = false;
  tone.exposure_ev = 2.0;
  CHECK(tone_map_scale(im, tone) == Approx(4.0));
}

TEST_CASE("PNG preview: exposure relative to the light, filmic roll-off", "[png]") {
  // The key × the light's illuminance maps to 0.18; exposure shifts it.
  Image im(2, 1);
  ToneMap tone;
  tone.light_lux = 2.0;
  tone.key = 1e-3;
  CHECK(tone_map_scale(im, tone) == Approx(0.18 / 2e-3));
  tone.exposure_ev = -1;
  CHECK(tone_map_scale(im, tone) == Approx(0.09 / 2e-3));
  // The curve: black stays black, monotone, a visible toe, highlights roll off below 1.
  CHECK(filmic_curve(0.0) == 0.0);
  CHECK(filmic_curve(-1.0) == 0.0);
  double last = 0;
  for (double x = 1e-4; x < 1e4; x *= 1.5) {
    const double y = filmic_curve(x);
    CHECK(y > last);
    CHECK(y < 1.0);
    last = y;
  }
  CHECK(filmic_curve(0.18) == Approx(0.26).margin(0.02)); // mid-grey: sRGB ~ 0.54
  CHECK(filmic_curve(100.0) > 0.98);
  CHECK(filmic_curve(INFINITY) == 1.0);
}
