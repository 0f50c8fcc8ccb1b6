// CIE colour matching fit, Rec.709 conversion, Planck's law and the Spectrum sampling.
#include "runtime/flare/spectrum.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace polyc::flare {
namespace {

// One lobe of the fit: a Gaussian with different widths left and right of its mean.
double lobe(double nm, double mean, double sigma_left, double sigma_right) {
  const double t = (nm - mean) / (nm < mean ? sigma_left : sigma_right);
  return std::exp(-0.5 * t * t);
}

double parse_number(const std::string& s, const std::string& whole) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size() || !std::isfinite(v))
    throw std::invalid_argument("spectrum '" + whole + "': '" + s + "' is not a number");
  return v;
}

std::vector<std::pair<double, double>> parse_pairs(const std::string& list, const std::string& whole) {
  std::vector<std::pair<double, double>> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    std::size_t end = list.find(',', start);
    if (end == std::string::npos) end = list.size();
    const std::string item = list.substr(start, end - start);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument("spectrum '" + whole + "': expected NM=WEIGHT, got '" + item + "'");
    out.emplace_back(parse_number(item.substr(0, eq), whole), parse_number(item.substr(eq + 1), whole));
    start = end + 1;
  }
  return out;
}

void check_points(const std::vector<std::pair<double, double>>& p, const char* what) {
  if (p.empty()) throw std::invalid_argument(std::string(what) + " spectrum needs a point");
  for (const auto& [nm, w] : p) {
    if (!(nm > 100.0 && nm < 5000.0))
      throw std::invalid_argument(std::string(what) + " spectrum: wavelength " + std::to_string(nm) +
                                  " nm outside 100..5000 nm");
    if (!(w >= 0.0) || !std::isfinite(w))
      throw std::invalid_argument(std::string(what) + " spectrum: weight at " + std::to_string(nm) +
                                  " nm must be finite and >= 0");
  }
}

} // namespace

Xyz cie1931_cmf(double nm) {
  // Wyman, Sloan, Shirley 2013, "Simple analytic approximations to the CIE XYZ colour matching
  // functions", multi-lobe fit: weights, means and left/right widths in nm.
  Xyz c;
  c.x = 1.056 * lobe(nm, 599.8, 37.9, 31.0) + 0.362 * lobe(nm, 442.0, 16.0, 26.7) - 0.065 * lobe(nm, 501.1, 20.4, 26.2);
  c.y = 0.821 * lobe(nm, 568.8, 46.9, 40.5) + 0.286 * lobe(nm, 530.9, 16.3, 31.1);
  c.z = 1.217 * lobe(nm, 437.0, 11.8, 36.0) + 0.681 * lobe(nm, 459.0, 26.0, 13.8);
  return c;
}

Rgb xyz_to_linear_srgb(const Xyz& c) {
  return {3.2404542 * c.x - 1.5371385 * c.y - 0.4985314 * c.z, -0.9692660 * c.x + 1.8760108 * c.y + 0.0415560 * c.z,
          0.0556434 * c.x - 0.2040259 * c.y + 1.0572252 * c.z};
}

double planck_radiance(double nm, double kelvin) {
  constexpr double h = 6.62607015e-34, c = 2.99792458e8, k = 1.380649e-23;
  const double lambda = nm * 1e-9;
  const double x = h * c / (lambda * k * kelvin);
  // W / (sr m² m) -> per nm; expm1 keeps the long-wavelength tail exact.
  return 2.0 * h * c * c / std::pow(lambda, 5) / std::expm1(x) * 1e-9;
}

Spectrum Spectrum::blackbody(double kelvin) {
  if (!(kelvin >= 500.0 && kelvin <= 1e6))
    throw std::invalid_argument("blackbody temperature " + std::to_string(kelvin) + " K outside 500..1e6 K");
  Spectrum s;
  s.kelvin_ = kelvin;
  return s;
}

Spectrum Spectrum::table(std::vector<std::pair<double, double>> points) {
  check_points(points, "table");
  if (points.size() == 1) return lines(std::move(points));
  std::sort(points.begin(), points.end());
  for (std::size_t i = 1; i < points.size(); ++i)
    if (points[i].first == points[i - 1].first)
      throw std::invalid_argument("table spectrum: wavelength " + std::to_string(points[i].first) + " nm given twice");
  Spectrum s;
  s.points_ = std::move(points);
  s.min_nm_ = s.points_.front().first;
  s.max_nm_ = s.points_.back().first;
  return s;
}

Spectrum Spectrum::lines(std::vector<std::pair<double, double>> lines) {
  check_points(lines, "line");
  Spectrum s;
  s.lines_ = true;
  std::sort(lines.begin(), lines.end());
  s.points_ = std::move(lines);
  double total = 0;
  for (const auto& l : s.points_) s.line_cdf_.push_back(total += l.second);
  if (!(total > 0)) throw std::invalid_argument("line spectrum: all weights are zero");
  for (double& v : s.line_cdf_) v /= total;
  s.min_nm_ = s.points_.front().first;
  s.max_nm_ = s.points_.back().first;
  return s;
}

Spectrum Spectrum::parse(const std::string& text) {
  const std::size_t colon = text.find(':');
  const std::string kind = colon == std::string::npos ? "" : text.substr(0, colon);
  const std::string rest = colon == std::string::npos ? text : text.substr(colon + 1);
  if (kind == "blackbody") return blackbody(parse_number(rest, text));
  if (kind == "table") return table(parse_pairs(rest, text));
  if (kind == "lines") return lines(parse_pairs(rest, text));
  if (kind == "mono") return monochromatic(parse_number(rest, text));
  if (kind.empty() && !text.empty() && (text.back() == 'K' || text.back() == 'k'))
    return blackbody(parse_number(text.substr(0, text.size() - 1), text));
  throw std::invalid_argument("spectrum '" + text +
                              "': expected blackbody:KELVIN, KELVINK, mono:NM, "
                              "table:NM=W,NM=W,... or lines:NM=W,...");
}

double Spectrum::power(double nm) const {
  if (lines_ || nm < min_nm_ || nm > max_nm_) return 0.0;
  if (kelvin_ > 0) return planck_radiance(nm, kelvin_);
  auto hi = std::lower_bound(points_.begin(), points_.end(), std::make_pair(nm, -1.0));
  if (hi == points_.begin()) return hi->second;
  auto lo = hi - 1;
  const double t = (nm - lo->first) / (hi->first - lo->first);
  return lo->second + t * (hi->second - lo->second);
}

std::string Spectrum::describe() const {
  char buf[64];
  if (kelvin_ > 0) {
    std::snprintf(buf, sizeof buf, "blackbody %.0f K", kelvin_);
    return buf;
  }
  std::string s = lines_ ? "lines" : "table";
  for (std::size_t i = 0; i < points_.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s%g=%g", i ? "," : " ", points_[i].first, points_[i].second);
    s += buf;
  }
  return s;
}

Xyz Spectrum::integrate_xyz() const {
  Xyz sum;
  if (lines_) {
    for (const auto& [nm, w] : points_) {
      const Xyz c = cie1931_cmf(nm);
      sum.x += w * c.x, sum.y += w * c.y, sum.z += w * c.z;
    }
    return sum;
  }
  // Composite Simpson at 0.25 nm: the lobes are ≥ 11.8 nm wide, so this is exact to ~1e-9.
  const int n = std::max(2, 2 * static_cast<int>(std::ceil((max_nm_ - min_nm_) / 0.5)));
  const double h = (max_nm_ - min_nm_) / n;
  for (int i = 0; i <= n; ++i) {
    const double nm = min_nm_ + i * h;
    const double w = (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * h / 3.0 * power(nm);
    const Xyz c = cie1931_cmf(nm);
    sum.x += w * c.x, sum.y += w * c.y, sum.z += w * c.z;
  }
  return sum;
}

double Spectrum::integrate_power() const {
  double sum = 0;
  if (lines_) {
    for (const auto& l : points_) sum += l.second;
    return sum;
  }
  const int n = std::max(2, 2 * static_cast<int>(std::ceil((max_nm_ - min_nm_) / 0.5)));
  const double h = (max_nm_ - min_nm_) / n;
  for (int i = 0; i <= n; ++i) sum += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * h / 3.0 * power(min_nm_ + i * h);
  return sum;
}

Spectrum::Sample Spectrum::sample(double u) const {
  if (lines_) {
    // Pick a line with probability ∝ its weight: the weight per sample is then the total.
    const auto it = std::upper_bound(line_cdf_.begin(), line_cdf_.end(), u);
    const std::size_t k = std::min<std::size_t>(it - line_cdf_.begin(), points_.size() - 1);
    double total = 0;
    for (const auto& l : points_) total += l.second;
    return {points_[k].first, total};
  }
  const double width = max_nm_ - min_nm_;
  const double nm = min_nm_ + u * width;
  return {nm, power(nm) * width};
}

} // namespace polyc::flare
