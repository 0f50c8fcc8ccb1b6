// Dispersion: the refractive index of a medium as a function of wavelength, n(λ).
// Header-only template on the scalar type S (double, or the compiler's Tps series), so the
// wavelength can be a polynomial variable. S needs only + - * / with double and sqrt by ADL.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

namespace polyc {

// Fraunhofer lines used for nd / Vd (nm).
inline constexpr double kLambdaD_nm = 587.56; // helium d line: where nd is defined
inline constexpr double kLambdaF_nm = 486.13; // hydrogen F line
inline constexpr double kLambdaC_nm = 656.27; // hydrogen C line

struct Dispersion {
  enum class Model {
    Constant,  // n(λ) = n_const: air (1), or a fixed non-dispersive index
    Sellmeier, // n² = 1 + Σ Bᵢ λ² / (λ² − Cᵢ), λ in µm, Cᵢ in µm² (Schott catalog form)
    Abbe,      // fitted to nd, Vd (two-term Cauchy, see abbe_cauchy_coefficients)
    // n² = c₀ + Σ cᵢ λ^(2 kᵢ), λ in µm, kᵢ integers (refractiveindex.info formula 3, the
    // Schott/Zemax "polynomial" and extended forms of the HOYA, HIKARI, SUMITA, OHARA catalogs)
    Polynomial,
  };
  Model model = Model::Constant;
  double n_const = 1.0;                             // Constant only
  std::array<double, 3> B{}, C{};                   // Sellmeier only
  double poly_c0 = 0;                               // Polynomial only: the constant c₀,
  std::array<double, 8> poly_c{};                   // the coefficients cᵢ (0 = no term)
  std::array<int, 8> poly_k{};                      // and the powers kᵢ of λ² (−6..2 in the catalogs)
  double nd = 1.0, vd = 0.0;                        // Abbe: the defining numbers; other models: derived values
  double lambda_min_nm = 300, lambda_max_nm = 2500; // range in which the model is valid

  bool operator==(const Dispersion&) const = default;
};

// The Abbe model n(λ) = A + K / λ² (λ in µm). Two numbers, two conditions, solved exactly:
//   n(587.56 nm) = nd                           →  A = nd − K / λd²
//   (nd − 1) / (n(486.13) − n(656.27)) = Vd      →  K = (nd − 1) / (Vd · (1/λF² − 1/λC²))
// so nd is reproduced exactly at the d line and Vd exactly from the F and C lines.
struct CauchyCoefficients {
  double A, K;
};
inline CauchyCoefficients abbe_cauchy_coefficients(double nd, double vd) {
  const double lf = kLambdaF_nm * 1e-3, lc = kLambdaC_nm * 1e-3, ld = kLambdaD_nm * 1e-3;
  const double K = (nd - 1.0) / (vd * (1.0 / (lf * lf) - 1.0 / (lc * lc)));
  return {nd - K / (ld * ld), K};
}

// n(λ) with λ in nm. Constant is written as `lambda * 0 + n` so that, for a series type, the
// result lives in the same variable space as the input without needing a constructor from double.
template <class S> S refractive_index(const Dispersion& d, const S& lambda_nm) {
  using std::sqrt;
  switch (d.model) {
  case Dispersion::Model::Sellmeier: {
    const S l2 = (lambda_nm * 1e-3) * (lambda_nm * 1e-3);
    S n2 = 1.0 + d.B[0] * l2 / (l2 - d.C[0]) + d.B[1] * l2 / (l2 - d.C[1]) + d.B[2] * l2 / (l2 - d.C[2]);
    return sqrt(n2);
  }
  case Dispersion::Model::Polynomial: {
    // Integer powers of λ² by repeated products, so a series λ stays a series (no pow).
    const S l2 = (lambda_nm * 1e-3) * (lambda_nm * 1e-3);
    const S inv_l2 = 1.0 / l2;
    S n2 = lambda_nm * 0.0 + d.poly_c0;
    for (std::size_t i = 0; i < d.poly_c.size(); ++i) {
      const int k = d.poly_k[i];
      if (d.poly_c[i] == 0) continue;
      if (k == 0) {
        n2 = n2 + d.poly_c[i];
        continue;
      }
      const S& base = k > 0 ? l2 : inv_l2;
      S power = base;
      for (int j = 1; j < (k > 0 ? k : -k); ++j) power = power * base;
      n2 = n2 + d.poly_c[i] * power;
    }
    return sqrt(n2);
  }
  case Dispersion::Model::Abbe: {
    const auto c = abbe_cauchy_coefficients(d.nd, d.vd);
    const S l2 = (lambda_nm * 1e-3) * (lambda_nm * 1e-3);
    return c.K / l2 + c.A;
  }
  case Dispersion::Model::Constant:
  default: return lambda_nm * 0.0 + d.n_const;
  }
}

// Convenience for plain doubles.
inline double index_at(const Dispersion& d, double lambda_nm) { return refractive_index<double>(d, lambda_nm); }

} // namespace polyc
