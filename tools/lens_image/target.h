// Procedural test targets printed on the scene plane: a uniform white field (vignetting), a
// checkerboard (distortion, lateral colour, sharpness), a Siemens star (resolution, astigmatism)
// and a grid of small bright dots on black (bokeh: each dot out of focus draws the iris).
#pragma once
#include <string>

namespace polyc::lens_image {

struct Target {
  enum class Kind { White, Checkerboard, Siemens, Points };
  Kind kind = Kind::White;
  int columns = 12, rows = 0; // checkerboard: squares across (rows follow, squares stay square); points: the grid
  int spokes = 24;            // siemens: dark and as many bright sectors
  double dot_radius = 0.004;  // points: radius as a fraction of the picture's width
  double dot_radiance = 1.0;  // points: radiance of a dot (the rest is black)

  // "white", "checkerboard[:N]", "siemens[:N]", "points[:CxR[:RADIUS]]"; throws
  // std::invalid_argument saying what is accepted.
  static Target parse(const std::string& text);
  // Whether the text names a target rather than a picture file.
  static bool is_target(const std::string& text);
  std::string describe() const;

  // Grey radiance at picture coordinates s (0 left .. 1 right) and t (0 top .. 1 bottom) of a
  // picture whose height is `aspect` times its width.
  double radiance(double s, double t, double aspect) const;
};

} // namespace polyc::lens_image
