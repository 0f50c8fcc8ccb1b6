// Splatting with per-sample normalized separable filter weights.
#include "runtime/flare/film.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace polyc::flare {
namespace {
constexpr int kMaxTaps = 33; // radius up to 16 pixels

// Normalized 1D weights of the pixels whose centres lie within the support around p. The tent
// (the common case, and the adaptive radius) is computed inline; other profiles go through
// Filter::evaluate.
int footprint(double p, const Filter& f, int& first, double* w) {
  const double r = std::max(f.radius, 0.5);
  first = static_cast<int>(std::ceil(p - 0.5 - r));
  int last = static_cast<int>(std::floor(p - 0.5 + r));
  if (last - first + 1 > kMaxTaps) last = first + kMaxTaps - 1;
  double total = 0;
  int n = 0;
  if (f.kind == Filter::Kind::Tent) {
    for (int i = first; i <= last; ++i, ++n) total += w[n] = std::max(0.0, r - std::abs(i + 0.5 - p));
  } else {
    for (int i = first; i <= last; ++i, ++n) total += w[n] = f.evaluate(i + 0.5 - p);
  }
  if (!(total > 0)) { // a point exactly on a zero of the profile: fall back to the nearest pixel
    first = static_cast<int>(std::floor(p));
    w[0] = 1.0;
    return 1;
  }
  const double inv = 1.0 / total;
  for (int k = 0; k < n; ++k) w[k] *= inv;
  return n;
}
} // namespace

Filter Filter::parse(const std::string& text) {
  Filter f;
  const std::size_t colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  if (kind == "box") f.kind = Kind::Box, f.radius = 0.5;
  else if (kind == "tent") f.kind = Kind::Tent, f.radius = 1.0;
  else if (kind == "gaussian") f.kind = Kind::Gaussian, f.radius = 1.5;
  else throw std::invalid_argument("filter '" + text + "': expected box, tent or gaussian[:RADIUS]");
  if (colon != std::string::npos) {
    std::size_t used = 0;
    try {
      f.radius = std::stod(text.substr(colon + 1), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != text.size() - colon - 1 || !(f.radius >= 0.5 && f.radius <= 16))
      throw std::invalid_argument("filter '" + text + "': radius must be 0.5..16 pixels");
  }
  return f;
}

std::string Filter::describe() const {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%s radius %g px",
                kind == Kind::Box    ? "box"
                : kind == Kind::Tent ? "tent"
                                     : "gaussian",
                radius);
  return buf;
}

double Filter::evaluate(double t) const {
  const double a = std::abs(t);
  if (a > radius) return 0.0;
  switch (kind) {
  case Kind::Box: return 1.0;
  case Kind::Tent: return radius - a;
  case Kind::Gaussian: {
    const double s = radius / 3.0;
    return std::exp(-0.5 * a * a / (s * s));
  }
  }
  return 0.0;
}

void Image::splat(double px, double py, const std::array<float, 3>& value, const Filter& filter, int row_begin,
                  int row_end) {
  if (!std::isfinite(px) || !std::isfinite(py)) return;
  const double r = filter.radius + 1.0;
  if (py < row_begin - r || py > row_end + r || px < -r || px > width_ + r) return;
  if (filter.kind == Filter::Kind::Tent && filter.radius == 1.0) {
    // Bilinear: the four pixels around the sample, weights (1 - f, f) per axis.
    const double fx = px - 0.5, fy = py - 0.5;
    const int i0 = static_cast<int>(std::floor(fx)), j0 = static_cast<int>(std::floor(fy));
    const double ax = fx - i0, ay = fy - j0;
    const double wxs[2] = {1.0 - ax, ax}, wys[2] = {1.0 - ay, ay};
    for (int dj = 0; dj < 2; ++dj) {
      const int j = j0 + dj;
      if (j < std::max(row_begin, 0) || j >= std::min(row_end, height_)) continue;
      double* row = &rgb_[3ull * (j * std::size_t(width_))];
      for (int di = 0; di < 2; ++di) {
        const int i = i0 + di;
        if (i < 0 || i >= width_) continue;
        const double w = wys[dj] * wxs[di];
        row[3 * i + 0] += w * value[0];
        row[3 * i + 1] += w * value[1];
        row[3 * i + 2] += w * value[2];
      }
    }
    return;
  }
  double wx[kMaxTaps], wy[kMaxTaps];
  int x0, y0;
  const int nx = footprint(px, filter, x0, wx);
  const int ny = footprint(py, filter, y0, wy);
  const int ja = std::max(y0, std::max(row_begin, 0));
  const int jb = std::min(y0 + ny, std::min(row_end, height_));
  const int ia = std::max(x0, 0), ib = std::min(x0 + nx, width_);
  for (int j = ja; j < jb; ++j) {
    double* row = &rgb_[3ull * (j * std::size_t(width_))];
    const double wj = wy[j - y0];
    for (int i = ia; i < ib; ++i) {
      const double w = wj * wx[i - x0];
      row[3 * i + 0] += w * value[0];
      row[3 * i + 1] += w * value[1];
      row[3 * i + 2] += w * value[2];
    }
  }
}

void Image::add(const Image& other) {
  if (other.width_ != width_ || other.height_ != height_) throw std::invalid_argument("Image::add: size mismatch");
  for (std::size_t k = 0; k < rgb_.size(); ++k) rgb_[k] += other.rgb_[k];
}

void Image::scale(double factor) {
  for (double& v : rgb_) v *= factor;
}

std::array<double, 3> Image::sum() const {
  std::array<double, 3> s{0, 0, 0};
  for (std::size_t k = 0; k < rgb_.size(); ++k) s[k % 3] += rgb_[k];
  return s;
}

double Image::max_value() const {
  double m = 0;
  for (double v : rgb_) m = std::max(m, v);
  return m;
}

SplatPyramid::SplatPyramid(int width, int height) {
  for (int l = 0; l < kLevels; ++l) levels_.emplace_back((width + (1 << l) - 1) >> l, (height + (1 << l) - 1) >> l);
}

int SplatPyramid::level_for(double radius) {
  int l = 0;
  while (l + 1 < kLevels && radius >= double(4 << l)) ++l;
  return l;
}

void SplatPyramid::splat(double px, double py, double radius, const std::array<float, 3>& value, Filter::Kind kind,
                         int band, int bands) {
  const int l = level_for(radius);
  Image& im = levels_[std::size_t(l)];
  const double s = 1.0 / double(1 << l);
  const int row0 = static_cast<int>(std::int64_t(band) * im.height() / bands);
  const int row1 = static_cast<int>(std::int64_t(band + 1) * im.height() / bands);
  Filter f;
  f.kind = kind;
  f.radius = std::max(radius * s, kind == Filter::Kind::Box ? 0.5 : 1.0);
  im.splat(px * s, py * s, value, f, row0, row1);
}

Image SplatPyramid::resolve() const {
  Image out = levels_[0];
  for (int l = 1; l < kLevels; ++l) add_upsampled(out, levels_[std::size_t(l)], 1 << l);
  return out;
}

void add_upsampled(Image& out, const Image& c, int r, int row_begin, int row_end) {
  // Gather form of a tent scatter of radius r: base pixel centre i + 0.5 lies at
  // t = (i + 0.5) / r - 0.5 in coarse pixel units, between coarse pixels floor(t) and
  // floor(t) + 1 with weights (1 - f, f). Each coarse pixel's weights are normalized over the
  // base pixels that exist, so nothing is lost at the frame's edges.
  struct Axis {
    std::vector<int> cell;
    std::vector<double> frac, norm;
  };
  auto axis = [r](int base, int coarse) {
    Axis a;
    a.norm.assign(std::size_t(coarse), 0.0);
    for (int i = 0; i < base; ++i) {
      const double t = (i + 0.5) / r - 0.5;
      const int k = static_cast<int>(std::floor(t));
      a.cell.push_back(k);
      a.frac.push_back(t - k);
      if (k >= 0 && k < coarse) a.norm[std::size_t(k)] += 1.0 - (t - k);
      if (k + 1 < coarse) a.norm[std::size_t(k + 1)] += t - k;
    }
    for (double& n : a.norm) n = n > 0 ? 1.0 / n : 0.0;
    return a;
  };
  const Axis ax = axis(out.width(), c.width()), ay = axis(out.height(), c.height());
  if (row_end < 0) row_end = out.height();
  for (int j = std::max(row_begin, 0); j < std::min(row_end, out.height()); ++j)
    for (int i = 0; i < out.width(); ++i) {
      double* o = out.pixel(i, j);
      for (int dy = 0; dy < 2; ++dy) {
        const int yy = ay.cell[std::size_t(j)] + dy;
        if (yy < 0 || yy >= c.height()) continue;
        const double fy = ay.frac[std::size_t(j)];
        const double wy = (dy ? fy : 1.0 - fy) * ay.norm[std::size_t(yy)];
        for (int dx = 0; dx < 2; ++dx) {
          const int xx = ax.cell[std::size_t(i)] + dx;
          if (xx < 0 || xx >= c.width()) continue;
          const double fx = ax.frac[std::size_t(i)];
          const double w = wy * (dx ? fx : 1.0 - fx) * ax.norm[std::size_t(xx)];
          const double* v = c.pixel(xx, yy);
          o[0] += w * v[0], o[1] += w * v[1], o[2] += w * v[2];
        }
      }
    }
}

double relative_l1(const Image& a, const Image& b) {
  if (a.width() != b.width() || a.height() != b.height())
    throw std::invalid_argument("relative_l1: image sizes differ");
  double diff = 0, ref = 0;
  for (std::size_t k = 0; k < a.data().size(); ++k) {
    diff += std::abs(a.data()[k] - b.data()[k]);
    ref += std::abs(b.data()[k]);
  }
  return ref > 0 ? diff / ref : (diff > 0 ? INFINITY : 0.0);
}

} // namespace polyc::flare
