// The starburst: the Fraunhofer diffraction pattern of the iris, |F{aperture}|², the far-field
// image of a point light through the opening (Airy disc for a circle, 2n spikes for an odd
// n-blade polygon, n for even). Computed once by FFT (FFTW3) of the aperture rasterized with
// exact coverage, drawn per wavelength with its size ∝ λ, centred on the light's image.
#pragma once
#include "runtime/flare/film.h"
#include "runtime/flare/iris.h"

#include <array>
#include <vector>

namespace polyc::flare {

class Starburst {
public:
  // n: FFT size (a power of two is fastest); padding: FFT domain / aperture diameter, so one
  // bin is λ / (padding · D) radians and the central lobe spans about 2.4 · padding bins.
  explicit Starburst(const Iris& iris, int n = 512, double padding = 4.0);

  int size() const { return n_; }
  // The pattern, normalized to sum 1, DC at (n/2, n/2), row-major.
  const std::vector<double>& pattern() const { return pattern_; }
  // Bilinear sample at bin coordinates relative to the centre (0 outside the domain).
  double at(double u, double v) const;

  // Adds the pattern carrying `total` (value summed over the image, per channel) centred at
  // pixel (cx, cy), `pixels_per_bin` pixels per FFT bin at 550 nm, scaled by nm / 550.
  void draw(Image& image, double cx, double cy, double pixels_per_bin, double nm,
            const std::array<double, 3>& total) const;

private:
  int n_;
  std::vector<double> pattern_;
};

} // namespace polyc::flare
