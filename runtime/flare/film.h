// The sensor as an image: pixel geometry (mm <-> pixels), an HDR RGB accumulation buffer and the
// reconstruction filter that splats each ray sample into it.
#pragma once
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace polyc::flare {

// Sensor rectangle centred on the optical axis, square pixels. Pixel column grows with sensor x
// and row with sensor y: the photographer's upright view (the lens inverts the scene, and
// looking from behind the camera along +z mirrors x once more).
struct FilmGeometry {
  int width = 1024, height = 683;
  double sensor_width_mm = 36.0; // height follows from the pixel count: square pixels

  double pitch_mm() const { return sensor_width_mm / width; }
  double sensor_height_mm() const { return pitch_mm() * height; }
  double pixel_area_mm2() const { return pitch_mm() * pitch_mm(); }
  // Continuous pixel coordinates: pixel (i, j) covers [i, i+1) x [j, j+1).
  double column(double x_mm) const { return 0.5 * width + x_mm / pitch_mm(); }
  double row(double y_mm) const { return 0.5 * height + y_mm / pitch_mm(); }
};

// Separable reconstruction filter in pixel units. Each splat is normalized over its own
// footprint, so every sample deposits exactly its weight (minus what falls off the frame):
// that is what makes a ghost's energy independent of the sample count.
struct Filter {
  enum class Kind { Box, Tent, Gaussian };
  Kind kind = Kind::Tent;
  double radius = 1.0; // support half-width in pixels (Gaussian: sigma = radius / 3)

  static Filter parse(const std::string& text); // "tent:1", "gaussian:2", "box:0.5"
  std::string describe() const;
  double evaluate(double t) const; // 1D profile, unnormalized, |t| in pixels
};

class Image {
public:
  Image() = default;
  Image(int width, int height) : width_(width), height_(height), rgb_(3ull * width * height) {}

  int width() const { return width_; }
  int height() const { return height_; }
  const double* pixel(int col, int row) const { return &rgb_[3ull * (row * std::size_t(width_) + col)]; }
  double* pixel(int col, int row) { return &rgb_[3ull * (row * std::size_t(width_) + col)]; }
  std::vector<double>& data() { return rgb_; }
  const std::vector<double>& data() const { return rgb_; }

  // Adds `value` (already divided by the pixel area) spread by `filter` around (px, py),
  // touching only rows in [row_begin, row_end) — the renderer gives each thread a band.
  void splat(double px, double py, const std::array<float, 3>& value, const Filter& filter, int row_begin, int row_end);
  void splat(double px, double py, const std::array<float, 3>& value, const Filter& filter) {
    splat(px, py, value, filter, 0, height_);
  }

  void add(const Image& other); // pixel-wise, same size
  void scale(double factor);
  std::array<double, 3> sum() const; // Σ over pixels, per channel
  double max_value() const;

private:
  int width_ = 0, height_ = 0;
  std::vector<double> rgb_; // row-major, RGB interleaved, linear Rec.709
};

// Adds `coarse` (pixels r base pixels wide, values per pixel) to `out`, spread by an
// energy-conserving tent of radius r: each coarse pixel's value is kept exactly, frame edges too.
// Only rows [row_begin, row_end) of `out` (row_end < 0: to the last), so threads can share it.
void add_upsampled(Image& out, const Image& coarse, int r, int row_begin = 0, int row_end = -1);

// An Image with coarser levels for wide splats. A splat of radius r (base pixels) goes to level
// L = floor(log2(r / 2)) (at most kLevels - 1), whose pixels are 2^L base pixels wide, so that
// it touches at most 9 × 9 pixels whatever its radius; resolve() adds each level into the base
// image by bilinear (tent) interpolation, which keeps every splat's energy.
class SplatPyramid {
public:
  static constexpr int kLevels = 4;
  SplatPyramid(int width, int height);

  static int level_for(double radius);
  // Rows are split into `bands` bands per level; this call touches only band `band` of the
  // splat's level (a thread per band, as for Image::splat with rows).
  void splat(double px, double py, double radius, const std::array<float, 3>& value, Filter::Kind kind, int band,
             int bands);
  // Base image plus the upsampled levels.
  Image resolve() const;

private:
  std::vector<Image> levels_;
};

// Relative L1 difference Σ|a-b| / Σ|b| over all channels (b is the reference).
double relative_l1(const Image& a, const Image& b);

} // namespace polyc::flare
