// Fresnel reflectance of one interface (unpolarized: the mean of s and p), bare or with a
// single-layer quarter-wave coating or a multi-layer stack (thin-film transfer matrices), written once on the scalar type S (double for the exact
// product along a path, Tps for the transmittance polynomial). Transmittance is 1 - R (lossless).
#pragma once

#include "compiler/optics/thin_film.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace polyc::paths {

// Thin-film data of a coated surface (frontend Coating): a layer of `index` whose optical
// thickness is a quarter of `design_nm` at normal incidence, or, when `stack` is set and not
// empty, those layers (listed from the air side; the event owns them).
struct CoatingLayer {
  bool present = false;
  double index = 1.38;
  double design_nm = 550.0;
  const std::vector<optics::ThinFilm>* stack = nullptr;
};

namespace detail {
inline double scalar_value(double v) { return v; }
template <class S> double scalar_value(const S& v) {
  return value(v); // Tps: the constant part (ADL: polyc::poly::value)
}
template <class S> constexpr bool is_double = std::is_same_v<S, double>;
} // namespace detail

// cos of the refraction angle for light from n1 into n2 at incidence cos_i; returns false on
// total internal reflection (only possible for S = double away from the axis: an expansion at
// the axis never meets it).
template <class S> bool cos_transmitted(const S& cos_i, const S& n1, const S& n2, S& cos_t) {
  using std::sqrt;
  const S ratio = n1 / n2;
  const S arg = 1.0 - ratio * ratio * (1.0 - cos_i * cos_i);
  if (detail::scalar_value(arg) <= 0.0) {
    if constexpr (!detail::is_double<S>)
      throw std::domain_error("total internal reflection at the expansion point of a light path");
    return false;
  }
  cos_t = sqrt(arg);
  return true;
}

// Amplitude reflection coefficients of one bare interface, with a consistent sign convention
// for s and p so that they combine in the thin-film formula.
template <class S> void amplitude_coefficients(const S& n1, const S& cos1, const S& n2, const S& cos2, S& rs, S& rp) {
  rs = (n1 * cos1 - n2 * cos2) / (n1 * cos1 + n2 * cos2);
  rp = (n2 * cos1 - n1 * cos2) / (n2 * cos1 + n1 * cos2);
}

// Reflectance of a single lossless film between two media, from the two interface amplitudes
// and the round-trip phase 2δ: R = (r01² + r12² + 2 r01 r12 cos 2δ) / (1 + r01² r12² + 2 r01 r12 cos 2δ).
template <class S> S film_reflectance(const S& r01, const S& r12, const S& cos_2delta) {
  const S cross = 2.0 * r01 * r12 * cos_2delta;
  return (r01 * r01 + r12 * r12 + cross) / (1.0 + r01 * r01 * r12 * r12 + cross);
}

// Reflectance and transmittance of a stack of lossless films between n1 (incidence cos_i) and
// n2 (cos_t), for one polarization, from the characteristic matrices of the layers. A layer's
// matrix [[cos δ, i sin δ / η], [i η sin δ, cos δ]] has a real diagonal and an imaginary
// off-diagonal, and so has their product: it is kept as four reals (a, b, c, d) =
// [[a, i b], [i c, d]], so S may be a Tps. η is the tilted admittance: n cos θ (s), n / cos θ (p).
template <class S> struct StackResponse { S reflectance, transmittance; };
template <class S>
StackResponse<S> stack_response(const S& cos_i, const S& n1, const S& n2, const S& cos_t,
                                const std::vector<optics::ThinFilm>& layers, bool reversed, bool p_polarized,
                                const S& lambda_nm) {
  using std::cos, std::sin;
  auto admittance = [&](const S& n, const S& c) { return p_polarized ? n / c : n * c; };
  S a = cos_i * 0.0 + 1.0, b = cos_i * 0.0, c = cos_i * 0.0, d = cos_i * 0.0 + 1.0;
  const std::size_t count = layers.size();
  for (std::size_t k = 0; k < count; ++k) {
    const optics::ThinFilm& f = layers[reversed ? count - 1 - k : k];
    const S nf = cos_i * 0.0 + f.index;
    S cos_f = cos_i;
    if (!cos_transmitted(cos_i, n1, nf, cos_f)) return {S(1.0), S(0.0)}; // evanescent: as TIR
    const S delta = (2.0 * std::numbers::pi * f.index * f.thickness_nm) * cos_f / lambda_nm;
    const S eta = admittance(nf, cos_f), cd = cos(delta), sd = sin(delta);
    const S bf = sd / eta, cf = eta * sd;
    const S a2 = a * cd - b * cf, b2 = a * bf + b * cd, c2 = c * cd + d * cf, d2 = d * cd - c * bf;
    a = a2, b = b2, c = c2, d = d2;
  }
  const S eta0 = admittance(n1, cos_i), etas = admittance(n2, cos_t);
  // (B, C) = M (1, η_s): B = a + i b η_s, C = i c + d η_s; r = (η0 B - C) / (η0 B + C).
  const S num_re = eta0 * a - d * etas, num_im = eta0 * b * etas - c;
  const S den_re = eta0 * a + d * etas, den_im = eta0 * b * etas + c;
  const S den2 = den_re * den_re + den_im * den_im;
  return {(num_re * num_re + num_im * num_im) / den2, 4.0 * eta0 * etas / den2};
}

// Unpolarized reflectance for light in n1 meeting the interface to n2 at incidence cos_i,
// at wavelength lambda_nm (only the coating uses it). Total internal reflection gives 1.
template <class S>
S reflectance(const S& cos_i, const S& n1, const S& n2, const CoatingLayer& coating, const S& lambda_nm) {
  using std::cos;
  S cos_t = cos_i;
  if (!cos_transmitted(cos_i, n1, n2, cos_t)) return S(1.0);
  if (coating.present && coating.stack && !coating.stack->empty()) {
    // Listed from the air side: a ray from the denser medium meets them in reverse.
    const bool reversed = detail::scalar_value(n1) > detail::scalar_value(n2);
    return 0.5 * (stack_response(cos_i, n1, n2, cos_t, *coating.stack, reversed, false, lambda_nm).reflectance +
                  stack_response(cos_i, n1, n2, cos_t, *coating.stack, reversed, true, lambda_nm).reflectance);
  }
  if (!coating.present) {
    S rs = cos_i, rp = cos_i;
    amplitude_coefficients(n1, cos_i, n2, cos_t, rs, rp);
    return 0.5 * (rs * rs + rp * rp);
  }
  // Inside the layer: Snell from n1, then the phase of one pass δ = 2π nc d cos_c / λ with
  // nc d = design/4, i.e. 2δ = π (design/λ) cos_c.
  const S nc = cos_i * 0.0 + coating.index;
  S cos_c = cos_i;
  if (!cos_transmitted(cos_i, n1, nc, cos_c)) return S(1.0); // evanescent in the layer: treated as TIR
  const S cos_2delta = cos(std::numbers::pi * coating.design_nm / lambda_nm * cos_c);
  S rs01 = cos_i, rp01 = cos_i, rs12 = cos_i, rp12 = cos_i;
  amplitude_coefficients(n1, cos_i, nc, cos_c, rs01, rp01);
  amplitude_coefficients(nc, cos_c, n2, cos_t, rs12, rp12);
  return 0.5 * (film_reflectance(rs01, rs12, cos_2delta) + film_reflectance(rp01, rp12, cos_2delta));
}

} // namespace polyc::paths
