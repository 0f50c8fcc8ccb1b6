// The band basis and its round-trip matrix, integrated on a 0.5 nm grid (lines: summed).
#include "tools/lens_image/rgb_spectrum.h"

#include <algorithm>
#include <cmath>

namespace polyc::lens_image {
namespace {

double smoothstep(double edge, double half_width, double nm) {
  const double t = std::clamp((nm - (edge - half_width)) / (2 * half_width), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

} // namespace

std::array<double, 3> RgbUpsampling::bands(double nm) {
  const double blue = 1.0 - smoothstep(490.0, 15.0, nm), red = smoothstep(590.0, 15.0, nm);
  return {red, 1.0 - red - blue, blue};
}

RgbUpsampling::RgbUpsampling(const flare::Spectrum& light) {
  double response[3][3] = {}; // [channel][band]
  auto add = [&](double nm, double power) {
    const flare::Rgb rgb = flare::xyz_to_linear_srgb(flare::cie1931_cmf(nm));
    const auto b = bands(nm);
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) response[c][k] += power * rgb[c] * b[k];
  };
  if (light.is_lines()) {
    for (const auto& [nm, w] : light.points()) add(nm, w);
  } else {
    const double lo = std::max(light.min_nm(), flare::kVisibleMinNm),
                 hi = std::min(light.max_nm(), flare::kVisibleMaxNm);
    for (double nm = lo; nm <= hi; nm += 0.5) add(nm, light.power(nm));
  }
  // White balance: each channel over its response to white (the bands sum to one).
  for (int c = 0; c < 3; ++c) {
    const double white = response[c][0] + response[c][1] + response[c][2];
    if (!(std::abs(white) > 0)) return; // a channel the light does not reach: keep the identity
    for (int k = 0; k < 3; ++k) response[c][k] /= white;
  }
  const auto& m = response;
  const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                     m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  if (!(std::abs(det) > 0.1)) return; // the bands are not told apart (a line or a narrow band)
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      const int r1 = (c + 1) % 3, r2 = (c + 2) % 3, c1 = (r + 1) % 3, c2 = (r + 2) % 3;
      inverse_[r][c] = (m[r1][c1] * m[r2][c2] - m[r1][c2] * m[r2][c1]) / det;
    }
  inverted_ = true;
}

std::array<double, 3> RgbUpsampling::mix(const std::array<double, 3>& rgb) const {
  std::array<double, 3> out{};
  for (int k = 0; k < 3; ++k) out[k] = inverse_[k][0] * rgb[0] + inverse_[k][1] * rgb[1] + inverse_[k][2] * rgb[2];
  return out;
}

} // namespace polyc::lens_image
