// Writing the rendered sensor image: OpenEXR (half or float RGB, with metadata attributes) and a
// tone-mapped 8-bit sRGB PNG preview; plus reading an EXR back (tests, comparisons).
#pragma once
#include "runtime/flare/film.h"

#include <map>
#include <string>

namespace polyc::flare {

enum class ExrPixelType { Half, Float };

// Writes linear RGB with one string attribute per metadata entry (e.g. "lens", "light",
// "samples"). Throws std::runtime_error with the file name on failure.
void write_exr(const std::string& path, const Image& image, const std::map<std::string, std::string>& metadata,
               ExrPixelType type = ExrPixelType::Float);

// Reads R, G, B of an EXR; string attributes land in *metadata when given.
Image read_exr(const std::string& path, std::map<std::string, std::string>* metadata = nullptr);

struct ToneMap {
  // Exposure in stops over the automatic one; the automatic exposure maps the 99.9th
  // percentile of the non-zero luminances to 1 (so a few hot pixels do not darken the rest).
  double exposure_ev = 0.0;
  bool automatic = true;
  double percentile = 0.999;
};

// The scale factor the tone map applies before the curve (for reporting).
double tone_map_scale(const Image& image, const ToneMap& tone);

// Tone-maps (scale, then x/(1+x) on the luminance keeping hue, sRGB transfer curve, 8 bit).
void write_png_preview(const std::string& path, const Image& image, const ToneMap& tone = {});

} // namespace polyc::flare
