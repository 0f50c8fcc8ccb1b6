// Where a path's entrance samples go: a piecewise-constant density on a grid over the sampling
// rectangle, growing with how much sensor area each pupil cell spreads to (√ of it), so the
// faint, spread-out parts of a ghost get samples too instead of sparse speckles. Cells whose
// rays miss the iris or the film keep a small floor, so the estimate stays unbiased.
#pragma once
#include <cstdint>
#include <vector>

namespace polyc::flare {

class PupilDensity {
public:
  static constexpr int kCells = 24;

  // Uniform over the rectangle; no footprint information.
  PupilDensity(double x0, double y0, double x1, double y1);
  // From the path evaluated at the (kCells+1)² grid nodes: sensor positions (NaN where the ray
  // is invalid) and whether the node's ray passes the iris and lands near the film.
  // importance = false keeps the density uniform but still records the footprints.
  PupilDensity(double x0, double y0, double x1, double y1, const std::vector<double>& sensor_x,
               const std::vector<double>& sensor_y, const std::vector<std::uint8_t>& live, bool importance);

  struct Point {
    double x, y;
    double pdf;  // per mm² of entrance plane
    float ratio; // sensor mm² per pupil mm² around the point; < 0 unknown
  };
  // Maps a point of the unit square (a stratified sample) into the rectangle.
  Point warp(double u, double v) const;

  double area() const { return (x1_ - x0_) * (y1_ - y0_); }

private:
  void build_cdfs(const std::vector<double>& weight);
  double x0_, y0_, x1_, y1_;
  std::vector<double> row_cdf_;  // kCells + 1
  std::vector<double> cell_cdf_; // kCells rows × (kCells + 1), normalized within each row
  std::vector<double> pdf_;      // per cell, per mm²
  std::vector<float> ratio_;     // per cell
  int live_cells_ = 0;
};

} // namespace polyc::flare
