// Exact area-coverage rasterization of polygons into the film. Each polygon carries a constant
// density (value per pixel area); every pixel receives density × (area of polygon ∩ pixel),
// exactly, whatever the polygon's size. Edges are accumulated as the x-derivative of their
// coverage per row (O(perimeter), not O(area)); resolve() integrates each row once. Polygons
// of either orientation add positively, so folded (mirrored) cells need no special case.
#pragma once
#include "runtime/flare/film.h"
#include "runtime/flare/page_buffer.h"

#include <array>
#include <vector>

namespace polyc::flare {

class CoverageFilm {
public:
  // A pixel's red, green, blue and a lane of padding: one aligned vector (two on SSE2), so a row
  // step adds two pixels with two vector operations instead of six scalar ones.
  // (Aligned to 32 bytes on every target: the baseline would give it 16, the x86-64-v3 clone 32.)
  using Px = double __attribute__((vector_size(32), aligned(32)));

  CoverageFilm(int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t row_bytes() const { return stride_ * sizeof(Px); }
  // Polygon xy[0..2n) in continuous pixel coordinates (pixel (i, j) covers [i, i+1) × [j, j+1)),
  // value = its total (density × its area). Only rows in [row_begin, row_end) are touched, so
  // threads owning disjoint bands may add the same polygons concurrently. A polygon of
  // (near-)zero area deposits its value at the pixel of its first vertex.
  void add_polygon(const float* xy, int n, const std::array<double, 3>& value, int row_begin, int row_end);
  // One directed edge of a region boundary: adds density × coverage of the region on its left
  // (the inside of a polygon with positive shoelace area). The edges of a closed polygon with
  // its density `density` / area give add_polygon's result; an edge shared by two regions is
  // drawn once with the difference of their densities (what each would add, summed).
  void add_boundary(double x0, double y0, double x1, double y1, const std::array<double, 3>& density, int row_begin,
                    int row_end) {
    add_edge(x0, y0, x1, y1, {-density[0], -density[1], -density[2]}, row_begin, row_end);
  }
  // The whole value at the pixel containing (px, py), if that pixel is in the band.
  void add_point(double px, double py, const std::array<double, 3>& value, int row_begin, int row_end);

  Image resolve() const;
  // Rows [row_begin, row_end) of resolve() into `out` (the film's size), so threads can share it.
  void resolve_rows(Image& out, int row_begin, int row_end) const;

private:
  void add_edge(double x0, double y0, double x1, double y1, const std::array<double, 3>& w, int row_begin, int row_end);
  Px* row_of(int row) { return static_cast<Px*>(acc_.data()) + std::size_t(row) * stride_; }
  const Px* row_of(int row) const { return static_cast<const Px*>(acc_.data()) + std::size_t(row) * stride_; }
  int width_, height_;
  std::size_t stride_; // pixels per row in memory: width + 1 (column `width` absorbs what lies
                       // right of the frame), padded against 4 KB aliasing (row_stride)
  PageBuffer acc_;
};

// Signed (shoelace) area of a polygon given as x, y pairs. (Inline: the grid rasterizer takes
// one per cell.)
inline double polygon_area(const float* xy, int n) {
  double a = 0;
  for (int k = 0; k < n; ++k) {
    const int m = k + 1 == n ? 0 : k + 1;
    a += double(xy[2 * k]) * xy[2 * m + 1] - double(xy[2 * m]) * xy[2 * k + 1];
  }
  return 0.5 * a;
}

// Clips a convex or non-convex polygon in place to the half-plane a·x + b·y + c <= 0
// (Sutherland–Hodgman step). xy holds x, y pairs.
void clip_half_plane(std::vector<double>& xy, double a, double b, double c);
// The same step from n vertices at xy into `out`, which must hold 4 n doubles (each vertex gives
// at most itself and one crossing); returns the vertices written. No allocation: the grid
// rasterizer clips every triangle this way between two buffers of its own.
std::size_t clip_half_plane(const double* xy, std::size_t n, double* out, double a, double b, double c);
// The same with the values f[k] = a·x + b·y + c of the n vertices given (the caller may have
// needed them already: a clip that keeps every vertex need not be made).
std::size_t clip_half_plane(const double* xy, const double* f, std::size_t n, double* out);

} // namespace polyc::flare
