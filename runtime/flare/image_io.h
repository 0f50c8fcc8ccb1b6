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
  // Exposure in stops over the automatic one. With light_lux > 0 the exposure is relative to
  // the light, as a photographer's would be: `key` × the light's illuminance maps to 0.18
  // (mid-grey before the curve), so a ghost of 1e-3 of the light is clearly visible (at the
  // default key, a dark grey of about 50/255), the
  // light's own image burns out to white and where no light falls stays black. Without it the
  // automatic exposure maps the `percentile` of the non-zero luminances to 1.
  double exposure_ev = 0.0;
  bool automatic = true;
  double percentile = 0.999;
  double light_lux = 0.0;
  double key = 5e-3;
};

// The filmic highlight roll-off, scene-linear (0.18 = mid-grey) to display-linear [0, 1):
// a rational fit of the ACES reference rendering's tone scale (toe, linear-ish middle,
// shoulder); applied per channel, so very bright colours desaturate towards white as film does.
double filmic_curve(double x);

// The scale factor the tone map applies before the curve (for reporting).
double tone_map_scale(const Image& image, const ToneMap& tone);

// Tone-maps (scale, the filmic curve per channel, the sRGB transfer curve, 8 bit).
void write_png_preview(const std::string& path, const Image& image, const ToneMap& tone = {});

} // namespace polyc::flare
