// Reading pictures for the scene plane and sampling them.
#include "tools/lens_image/picture.h"

#include "runtime/flare/image_io.h"

#include <png.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <vector>

namespace polyc::lens_image {
namespace {

std::string lower_extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string e = path.substr(dot + 1);
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

void check_readable(const std::string& path) {
  std::ifstream probe(path, std::ios::binary);
  if (!probe) throw PictureError(path + ": error: cannot open the picture: " + std::strerror(errno));
}

} // namespace

flare::Image read_png_linear(const std::string& path) {
  check_readable(path);
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str()))
    throw PictureError(path + ": error: not a readable PNG image (libpng: " + image.message + ")");
  image.format = PNG_FORMAT_LINEAR_RGB; // 16-bit linear: libpng undoes the transfer curve
  if (image.width == 0 || image.height == 0) {
    png_image_free(&image);
    throw PictureError(path + ": error: the PNG image is empty");
  }
  std::vector<png_uint_16> pixels(PNG_IMAGE_SIZE(image) / sizeof(png_uint_16));
  if (!png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr)) {
    const std::string message = image.message;
    png_image_free(&image);
    throw PictureError(path + ": error: the PNG image is damaged (libpng: " + message + ")");
  }
  flare::Image rgb(static_cast<int>(image.width), static_cast<int>(image.height));
  for (std::size_t k = 0; k < rgb.data().size(); ++k) rgb.data()[k] = pixels[k] / 65535.0;
  return rgb;
}

Picture Picture::read(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != "png" && ext != "exr")
    throw PictureError(path + ": error: unknown picture format '" + ext +
                       "': give a .png (sRGB) or .exr (linear RGB) file, or a target (checkerboard, siemens, "
                       "points, white)");
  flare::Image rgb;
  if (ext == "png") {
    rgb = read_png_linear(path);
  } else {
    check_readable(path);
    try {
      rgb = flare::read_exr(path);
    } catch (const std::exception& e) {
      std::string why = e.what(); // "PATH: cannot read OpenEXR: REASON"
      if (why.rfind(path + ": ", 0) == 0) why.erase(0, path.size() + 2);
      throw PictureError(path + ": error: " + why);
    }
    if (rgb.width() <= 0 || rgb.height() <= 0) throw PictureError(path + ": error: the OpenEXR image is empty");
    for (int j = 0; j < rgb.height(); ++j)
      for (int i = 0; i < rgb.width(); ++i)
        for (int c = 0; c < 3; ++c) {
          const double v = rgb.pixel(i, j)[c];
          if (!std::isfinite(v) || v < 0)
            throw PictureError(path + ": error: pixel (" + std::to_string(i) + ", " + std::to_string(j) +
                               ") has the value " + std::to_string(v) +
                               ": scene radiance must be finite and not negative");
        }
  }
  return Picture(std::move(rgb));
}

} // namespace polyc::lens_image
