// OpenEXR through the Imf scanline API; PNG through libpng's simplified error handling.
#include "runtime/flare/image_io.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <half.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <vector>

namespace polyc::flare {
namespace {

double luminance(const double* rgb) { // Rec.709 Y
  return 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2];
}

double srgb_encode(double v) {
  v = std::clamp(v, 0.0, 1.0);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

} // namespace

void write_exr(const std::string& path, const Image& image, const std::map<std::string, std::string>& metadata,
               ExrPixelType type) {
  const int w = image.width(), h = image.height();
  if (w <= 0 || h <= 0) throw std::runtime_error(path + ": cannot write an empty image");
  try {
    Imf::Header header(w, h);
    for (const auto& [key, value] : metadata) header.insert(key, Imf::StringAttribute(value));
    const Imf::PixelType pt = type == ExrPixelType::Half ? Imf::HALF : Imf::FLOAT;
    const char* names[3] = {"R", "G", "B"};
    for (const char* n : names) header.channels().insert(n, Imf::Channel(pt));
    Imf::FrameBuffer fb;
    std::vector<float> planes_f;
    std::vector<half> planes_h;
    const std::size_t n = std::size_t(w) * h;
    if (type == ExrPixelType::Float) planes_f.resize(3 * n);
    else planes_h.resize(3 * n);
    for (std::size_t p = 0; p < n; ++p)
      for (int c = 0; c < 3; ++c) {
        const double v = image.data()[3 * p + c];
        if (type == ExrPixelType::Float) planes_f[c * n + p] = static_cast<float>(v);
        else planes_h[c * n + p] = half(static_cast<float>(v));
      }
    for (int c = 0; c < 3; ++c) {
      char* base = type == ExrPixelType::Float ? reinterpret_cast<char*>(&planes_f[c * n])
                                               : reinterpret_cast<char*>(&planes_h[c * n]);
      const std::size_t size = type == ExrPixelType::Float ? sizeof(float) : sizeof(half);
      fb.insert(names[c], Imf::Slice(pt, base, size, size * w));
    }
    Imf::OutputFile file(path.c_str(), header);
    file.setFrameBuffer(fb);
    file.writePixels(h);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot write OpenEXR: " + e.what());
  }
}

Image read_exr(const std::string& path, std::map<std::string, std::string>* metadata) {
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
    if (metadata)
      for (auto it = file.header().begin(); it != file.header().end(); ++it)
        if (const auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute()))
          (*metadata)[it.name()] = s->value();
    std::vector<float> planes(3ull * w * h);
    Imf::FrameBuffer fb;
    const char* names[3] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c) {
      // Slices address the data window in absolute coordinates: shift the base pointer.
      char* base = reinterpret_cast<char*>(&planes[std::size_t(c) * w * h]) -
                   (std::ptrdiff_t(dw.min.x) + std::ptrdiff_t(dw.min.y) * w) * sizeof(float);
      fb.insert(names[c], Imf::Slice(Imf::FLOAT, base, sizeof(float), sizeof(float) * w));
    }
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    Image image(w, h);
    for (std::size_t p = 0; p < std::size_t(w) * h; ++p)
      for (int c = 0; c < 3; ++c) image.data()[3 * p + c] = planes[c * std::size_t(w) * h + p];
    return image;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot read OpenEXR: " + e.what());
  }
}

double filmic_curve(double x) {
  if (!(x > 0)) return 0.0;
  if (!std::isfinite(x)) return 1.0;
  // Narkowicz's fit of the ACES RRT + ODT tone scale (a, b, c, d, e), scaled so that its
  // asymptote is 1 rather than 1.033.
  constexpr double a = 2.51, b = 0.03, c = 2.43, d = 0.59, e = 0.14;
  return std::min(x * (a * x + b) / (x * (c * x + d) + e) * (c / a), 1.0);
}

double tone_map_scale(const Image& image, const ToneMap& tone) {
  double scale = 1.0;
  if (tone.light_lux > 0 && tone.key > 0) {
    scale = 0.18 / (tone.key * tone.light_lux);
  } else if (tone.automatic) {
    std::vector<double> lum;
    lum.reserve(std::size_t(image.width()) * image.height());
    for (std::size_t p = 0; p < image.data().size(); p += 3) {
      const double y = luminance(&image.data()[p]);
      if (y > 0 && std::isfinite(y)) lum.push_back(y);
    }
    if (!lum.empty()) {
      const auto k = static_cast<std::size_t>(tone.percentile * (lum.size() - 1));
      std::nth_element(lum.begin(), lum.begin() + k, lum.end());
      // The percentile luminance lands at 1, i.e. 0.5 after x/(1+x): ghost cores bright, the
      // veil of the large faint ghosts dark grey, as the eye would see them.
      scale = 1.0 / lum[k];
    }
  }
  return scale * std::exp2(tone.exposure_ev);
}

void write_png_preview(const std::string& path, const Image& image, const ToneMap& tone) {
  const int w = image.width(), h = image.height();
  const double scale = tone_map_scale(image, tone);
  std::vector<unsigned char> pixels(3ull * w * h);
  for (std::size_t p = 0; p < std::size_t(w) * h; ++p)
    for (int c = 0; c < 3; ++c) {
      double v = image.data()[3 * p + c] * scale;
      v = std::isfinite(v) ? std::max(v, 0.0) : 0.0;
      v = filmic_curve(v); // per channel: bright cores desaturate towards white
      pixels[3 * p + c] = static_cast<unsigned char>(std::lround(255.0 * srgb_encode(v)));
    }

  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!file) throw std::runtime_error(path + ": cannot open for writing");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(path + ": libpng initialization failed");
  }
  std::vector<png_bytep> rows(h);
  for (int j = 0; j < h; ++j) rows[j] = &pixels[3ull * j * w];
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(path + ": libpng failed while writing");
  }
  png_init_io(png, file.get());
  png_set_IHDR(png, info, w, h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
}

} // namespace polyc::flare
