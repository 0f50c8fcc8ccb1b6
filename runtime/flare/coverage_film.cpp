// Edge accumulation: along one row, a directed edge contributes to pixel i the signed area
// between the edge and the pixel's right side, c(i) = d · mean_t clamp(i + 1 - x(t), 0, 1),
// d the row height it spans (negative going up). Storing c(i) - c(i - 1) makes a running sum
// along the row give the coverage; closed polygons sum to their area in every pixel.
#include "runtime/flare/coverage_film.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

// add_edge is the renderer's hot loop. On x86-64 with ifunc support it is compiled twice, for the
// baseline and for x86-64-v3 (AVX2 and FMA: one instruction per floor, 256-bit pixels), and the
// loader picks one for the CPU. Contraction into FMAs is off for this file (CMakeLists.txt), so
// both clones give the same bits.
#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__)
#define POLYC_FILM_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define POLYC_FILM_CLONES
#endif

namespace polyc::flare {
namespace {
int positive(int n) {
  if (n <= 0) throw std::invalid_argument("CoverageFilm: size must be positive");
  return n;
}

// Pixels per row in memory: width + 1, padded so that rows 1 to 8 apart lie at least 14 pixels
// apart modulo 4 KB. An edge walks down a column; were consecutive rows 4 KB apart modulo a
// pixel or two, each row's load would wait on the previous row's store (4K aliasing).
std::size_t row_stride(int width) {
  const std::size_t s = std::size_t(width) + 1;
  return s + (14 + 128 - s % 128) % 128;
}

using Px = CoverageFilm::Px;

// One row of an edge: it enters the row at x = xa and leaves at xb, spanning height d (signed).
[[gnu::always_inline]] inline void add_row(Px* row, int width, double d, double xa, double xb, const Px& w) {
  const double lo = std::min(xa, xb), hi = std::max(xa, xb);
  const double flo = std::floor(lo);
  if (flo == std::floor(hi)) { // within one column (the common case): c = d (i + 1 - mean x)
    if (flo >= width) return;
    if (flo < 0) {
      row[0] += d * w;
      return;
    }
    const int i = static_cast<int>(flo);
    const double c = d * (flo + 1.0 - 0.5 * (xa + xb));
    row[i] += c * w;
    row[i + 1] += (d - c) * w;
    return;
  }
  // Pixels left of `first` are not reached (c = 0); from `last` on, c = d. In between, with
  // k = d / (hi - lo) the height per unit of x: c = k (f + 1 - lo)² / 2 at f = floor(lo),
  // k (i - lo + 1/2) for f < i < floor(hi), d - k u² / 2 at floor(hi) (u = hi - floor(hi)): the
  // integral of the clamp in closed form. Along the ramp consecutive pixels differ by k, so a
  // long span costs one vector add per pixel. (f and g clamped to the frame's columns: beyond
  // them the cases are the same.)
  const double cols = width;
  const int f = static_cast<int>(std::clamp(flo, -1.0, cols));
  const int g = static_cast<int>(std::clamp(std::floor(hi), -1.0, cols));
  const int first = std::max(f, 0);
  const int last = std::clamp(g + 1, first, width);
  if (first >= width) return; // entirely right of the frame
  const double k = d / (hi - lo);
  double prev = 0.0;
  int i = first;
  if (i == f && i < last) { // the pixel where the edge enters
    prev = 0.5 * k * (f + 1 - lo) * (f + 1 - lo);
    row[i++] += prev * w;
  }
  const int ramp_end = std::min(g, last);
  if (i < ramp_end) {
    const double c = k * (i - lo + 0.5);
    row[i++] += (c - prev) * w;
    const Px kw = k * w;
    for (; i < ramp_end; ++i) row[i] += kw;
    prev = k * (ramp_end - 1 - lo + 0.5);
  }
  if (i < last) { // the pixel where it leaves
    const double u = hi - g, c = d - 0.5 * k * u * u;
    row[i] += (c - prev) * w;
    prev = c;
  }
  row[last] += (d - prev) * w;
}

} // namespace

CoverageFilm::CoverageFilm(int width, int height)
    : width_(positive(width)), height_(positive(height)), stride_(row_stride(width)),
      acc_(stride_ * std::size_t(height) * sizeof(Px)) {}

POLYC_FILM_CLONES void CoverageFilm::add_edge(double x0, double y0, double x1, double y1,
                                              const std::array<double, 3>& weight, int row_begin, int row_end) {
  if (y0 == y1) return;
  double sign = 1.0;
  if (y0 > y1) std::swap(x0, x1), std::swap(y0, y1), sign = -1.0;
  // (Rows and columns are clamped to the frame before they become ints: a wild polynomial can put
  // a vertex at 1e12 pixels.)
  const double rows = height_;
  const int ra = std::max(static_cast<int>(std::clamp(std::floor(y0), 0.0, rows)), row_begin);
  const int rb = std::min(static_cast<int>(std::clamp(std::ceil(y1), 0.0, rows)), row_end);
  const double slope = (x1 - x0) / (y1 - y0);
  const Px w = {weight[0], weight[1], weight[2], 0.0};
  for (int r = ra; r < rb; ++r) {
    const double ya = std::max(y0, double(r)), yb = std::min(y1, double(r + 1));
    if (yb > ya) add_row(row_of(r), width_, sign * (yb - ya), x0 + (ya - y0) * slope, x0 + (yb - y0) * slope, w);
  }
}

void CoverageFilm::add_polygon(const float* xy, int n, const std::array<double, 3>& value, int row_begin, int row_end) {
  if (n < 3) return;
  float ylo = xy[1], yhi = xy[1], xlo = xy[0], xhi = xy[0];
  for (int k = 1; k < n; ++k) {
    ylo = std::min(ylo, xy[2 * k + 1]), yhi = std::max(yhi, xy[2 * k + 1]);
    xlo = std::min(xlo, xy[2 * k]), xhi = std::max(xhi, xy[2 * k]);
  }
  if (yhi < std::max(row_begin, 0) || ylo >= std::min(row_end, height_) || xhi < 0 || xlo >= width_) return;
  const double area = polygon_area(xy, n);
  // Within one pixel, or degenerate: the whole value lands in that pixel, exactly as coverage would.
  if (std::floor(xlo) == std::floor(xhi) && std::floor(ylo) == std::floor(yhi)) {
    add_point(0.5 * (xlo + xhi), 0.5 * (ylo + yhi), value, row_begin, row_end);
    return;
  }
  if (!(std::abs(area) > 1e-9)) {
    add_point(xy[0], xy[1], value, row_begin, row_end);
    return;
  }
  // Positive orientation (shoelace area > 0) accumulates -area: flip so every polygon adds.
  const double s = -1.0 / area;
  const std::array<double, 3> w = {value[0] * s, value[1] * s, value[2] * s};
  for (int k = 0; k < n; ++k) {
    const int m = k + 1 == n ? 0 : k + 1;
    add_edge(xy[2 * k], xy[2 * k + 1], xy[2 * m], xy[2 * m + 1], w, row_begin, row_end);
  }
}

void CoverageFilm::add_point(double px, double py, const std::array<double, 3>& value, int row_begin, int row_end) {
  if (!(px >= 0 && px < width_ && py >= 0 && py < height_)) return;
  const int i = static_cast<int>(px), j = static_cast<int>(py);
  if (j < row_begin || j >= row_end) return;
  const Px v = {value[0], value[1], value[2], 0.0};
  Px* row = row_of(j);
  row[i] += v;
  row[i + 1] -= v;
}

Image CoverageFilm::resolve() const {
  Image out(width_, height_);
  resolve_rows(out, 0, height_);
  return out;
}

void CoverageFilm::resolve_rows(Image& out, int row_begin, int row_end) const {
  for (int j = std::max(row_begin, 0); j < std::min(row_end, height_); ++j) {
    const Px* row = row_of(j);
    Px run = {0, 0, 0, 0};
    for (int i = 0; i < width_; ++i) {
      run += row[i];
      double* p = out.pixel(i, j);
      p[0] = run[0], p[1] = run[1], p[2] = run[2];
    }
  }
}

namespace {
// The Sutherland–Hodgman step with f(k) = a·x + b·y + c of vertex k, however it is found.
template <class F> std::size_t clip_by(const double* xy, std::size_t n, double* o, F f) {
  std::size_t len = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t m = k + 1 == n ? 0 : k + 1;
    const double px = xy[2 * k], py = xy[2 * k + 1], fp = f(k), fq = f(m);
    if (fp <= 0) o[len++] = px, o[len++] = py;
    if ((fp <= 0) != (fq <= 0)) {
      const double qx = xy[2 * m], qy = xy[2 * m + 1], t = fp / (fp - fq);
      o[len++] = px + t * (qx - px), o[len++] = py + t * (qy - py);
    }
  }
  return len / 2;
}
} // namespace

std::size_t clip_half_plane(const double* xy, const double* f, std::size_t n, double* out) {
  return clip_by(xy, n, out, [f](std::size_t k) { return f[k]; });
}

std::size_t clip_half_plane(const double* xy, std::size_t n, double* out, double a, double b, double c) {
  return clip_by(xy, n, out, [&](std::size_t k) { return a * xy[2 * k] + b * xy[2 * k + 1] + c; });
}

void clip_half_plane(std::vector<double>& xy, double a, double b, double c) {
  const std::size_t n = xy.size() / 2;
  if (n == 0) return;
  std::vector<double> out(4 * n); // each vertex gives at most itself and one crossing
  out.resize(2 * clip_half_plane(xy.data(), n, out.data(), a, b, c));
  xy.swap(out);
}

} // namespace polyc::flare
