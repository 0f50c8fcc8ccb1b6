// RGB pictures as spectral reflectances: each pixel's linear Rec.709 RGB becomes a mix of three
// smooth bands (blue below 490 nm, green to 590 nm, red above; 15 nm smoothstep transitions;
// the bands sum to one, so grey stays flat), mixed so that the picture's colour under the light,
// white-balanced, is its RGB again.
#pragma once
#include "runtime/flare/spectrum.h"

#include <array>

namespace polyc::lens_image {

class RgbUpsampling {
public:
  // The round-trip matrix under `light`: response[c][k] is the white-balanced channel c of band
  // k lit by it. A light too narrow to tell the bands apart (a line) keeps the RGB as the mix.
  explicit RgbUpsampling(const flare::Spectrum& light);

  // The band weights (red, green, blue bands) whose spectrum has colour `rgb` under the light;
  // saturated primaries get small negative weights in the other bands (≤ 4 % for equal energy).
  std::array<double, 3> mix(const std::array<double, 3>& rgb) const;
  // Band values at nm: red, green, blue; they sum to one.
  static std::array<double, 3> bands(double nm);
  static double reflectance(const std::array<double, 3>& mix, double nm) {
    const auto b = bands(nm);
    return mix[0] * b[0] + mix[1] * b[1] + mix[2] * b[2];
  }
  bool inverted() const { return inverted_; }

private:
  double inverse_[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  bool inverted_ = false;
};

} // namespace polyc::lens_image
