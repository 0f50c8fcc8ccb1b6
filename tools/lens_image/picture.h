// The picture on the scene plane: a linear RGB raster read from OpenEXR (linear already) or PNG
// (sRGB-encoded, decoded to linear by libpng).
#pragma once
#include "runtime/flare/film.h"

#include <stdexcept>
#include <string>

namespace polyc::lens_image {

// A file that cannot be read as a picture: the message names the file and what is wrong.
struct PictureError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Picture {
public:
  Picture() = default;
  explicit Picture(flare::Image rgb) : rgb_(std::move(rgb)) {}

  // .exr or .png by the extension; throws PictureError for a missing file, a file that is not
  // that format, an empty image or a non-finite / negative EXR value.
  static Picture read(const std::string& path);

  int width() const { return rgb_.width(); }
  int height() const { return rgb_.height(); }
  // Row 0 is the top of the picture.
  const flare::Image& image() const { return rgb_; }

private:
  flare::Image rgb_;
};

// PNG through libpng's simplified API, converted to linear light (16 bit, the sRGB curve or the
// file's gAMA undone by libpng). Throws PictureError.
flare::Image read_png_linear(const std::string& path);

} // namespace polyc::lens_image
