// Aperture → CoverageFilm (exact area per FFT cell) → real-to-complex FFT → |F|², completed by
// Hermitian symmetry and shifted so that the zero frequency sits in the middle.
#include "runtime/flare/starburst.h"

#include "runtime/flare/coverage_film.h"

#include <fftw3.h>

#include <cmath>
#include <memory>
#include <stdexcept>

namespace polyc::flare {
namespace {

// The opening's vertices: where consecutive half-planes meet.
std::vector<float> iris_polygon(const Iris& iris, double scale, double centre) {
  const std::vector<Iris::HalfPlane> h = iris.half_planes();
  std::vector<float> xy;
  for (std::size_t k = 0; k < h.size(); ++k) {
    const Iris::HalfPlane& a = h[k];
    const Iris::HalfPlane& b = h[(k + 1) % h.size()];
    const double det = a.nx * b.ny - a.ny * b.nx;
    const double x = (a.offset * b.ny - b.offset * a.ny) / det, y = (a.nx * b.offset - b.nx * a.offset) / det;
    xy.push_back(float(centre + x * scale)), xy.push_back(float(centre + y * scale));
  }
  return xy;
}

} // namespace

Starburst::Starburst(const Iris& iris, int n, double padding) : n_(n) {
  if (n < 16 || n > 8192) throw std::invalid_argument("starburst FFT size must be 16..8192");
  if (!(padding >= 1.0)) throw std::invalid_argument("starburst padding must be >= 1");
  const double scale = n / (padding * 2.0 * iris.radius()); // FFT cells per mm
  const std::vector<float> poly = iris_polygon(iris, scale, 0.5 * n);
  CoverageFilm film(n, n);
  film.add_polygon(poly.data(), int(poly.size() / 2), {std::abs(polygon_area(poly.data(), int(poly.size() / 2))), 0, 0},
                   0, n);
  const Image aperture = film.resolve();

  const int half = n / 2 + 1;
  std::unique_ptr<double, void (*)(void*)> in(fftw_alloc_real(std::size_t(n) * n), fftw_free);
  std::unique_ptr<fftw_complex, void (*)(void*)> out(fftw_alloc_complex(std::size_t(n) * half), fftw_free);
  if (!in || !out) throw std::runtime_error("starburst: FFTW allocation failed");
  fftw_plan plan = fftw_plan_dft_r2c_2d(n, n, in.get(), out.get(), FFTW_ESTIMATE);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) in.get()[std::size_t(j) * n + i] = aperture.pixel(i, j)[0];
  fftw_execute(plan);
  fftw_destroy_plan(plan);

  pattern_.assign(std::size_t(n) * n, 0.0);
  double sum = 0;
  for (int ky = 0; ky < n; ++ky)
    for (int kx = 0; kx < n; ++kx) {
      // F(kx, ky) for kx > n/2 is conj F(n - kx, n - ky).
      const bool direct = kx < half;
      const int sx = direct ? kx : n - kx, sy = direct ? ky : (n - ky) % n;
      const fftw_complex& c = out.get()[std::size_t(sy) * half + sx];
      const double p = c[0] * c[0] + c[1] * c[1];
      const int px = (kx + n / 2) % n, py = (ky + n / 2) % n; // shift: DC to the middle
      pattern_[std::size_t(py) * n + px] = p;
      sum += p;
    }
  for (double& p : pattern_) p /= sum;
}

double Starburst::at(double u, double v) const {
  const double x = u + 0.5 * n_, y = v + 0.5 * n_;
  const int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
  if (i < 0 || j < 0 || i + 1 >= n_ || j + 1 >= n_) return 0.0;
  const double fx = x - i, fy = y - j;
  const double* r0 = &pattern_[std::size_t(j) * n_ + i];
  const double* r1 = r0 + n_;
  return (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
}

// The pattern averaged over a pixel (2 × 2 samples): the rings finer than a pixel blur out
// instead of aliasing.
static double pixel_mean(const Starburst& b, double u, double v, double step) {
  const double h = 0.25 * step;
  return 0.25 * (b.at(u - h, v - h) + b.at(u + h, v - h) + b.at(u - h, v + h) + b.at(u + h, v + h));
}

void Starburst::draw(Image& image, double cx, double cy, double pixels_per_bin, double nm,
                     const std::array<double, 3>& total) const {
  const double s = pixels_per_bin * nm / 550.0; // pixels per bin at this wavelength
  if (!(s > 0) || !std::isfinite(cx) || !std::isfinite(cy)) return;
  const double reach = 0.5 * n_ * s;
  const int i0 = std::max(0, static_cast<int>(std::floor(cx - reach)));
  const int i1 = std::min(image.width(), static_cast<int>(std::ceil(cx + reach)));
  const int j0 = std::max(0, static_cast<int>(std::floor(cy - reach)));
  const int j1 = std::min(image.height(), static_cast<int>(std::ceil(cy + reach)));
  // The resampled pattern is normalized over every pixel it reaches (in the frame or not), so
  // it deposits exactly `total` when it fits the frame.
  const int a0 = static_cast<int>(std::floor(cx - reach)), a1 = static_cast<int>(std::ceil(cx + reach));
  const int b0 = static_cast<int>(std::floor(cy - reach)), b1 = static_cast<int>(std::ceil(cy + reach));
  double norm = 0;
  for (int j = b0; j < b1; ++j)
    for (int i = a0; i < a1; ++i) norm += pixel_mean(*this, (i + 0.5 - cx) / s, (j + 0.5 - cy) / s, 1.0 / s);
  if (!(norm > 0)) return;
  for (int j = j0; j < j1; ++j)
    for (int i = i0; i < i1; ++i) {
      const double p = pixel_mean(*this, (i + 0.5 - cx) / s, (j + 0.5 - cy) / s, 1.0 / s) / norm;
      if (p == 0) continue;
      double* px = image.pixel(i, j);
      for (int c = 0; c < 3; ++c) px[c] += p * total[c];
    }
}

} // namespace polyc::flare
