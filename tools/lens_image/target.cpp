// The procedural targets, evaluated exactly at each ray's hit (the Monte Carlo samples do the
// anti-aliasing).
#include "tools/lens_image/target.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

namespace polyc::lens_image {
namespace {

int parse_count(const std::string& text, const std::string& whole, const char* what) {
  std::size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || v < 1 || v > 10000)
    throw std::invalid_argument("target '" + whole + "': " + what + " must be a whole number from 1 to 10000, got '" +
                                text + "'");
  return v;
}

} // namespace

bool Target::is_target(const std::string& text) {
  const std::string head = text.substr(0, text.find(':'));
  return head == "white" || head == "checkerboard" || head == "siemens" || head == "points";
}

Target Target::parse(const std::string& text) {
  const std::size_t colon = text.find(':');
  const std::string head = text.substr(0, colon);
  const std::string rest = colon == std::string::npos ? std::string() : text.substr(colon + 1);
  Target t;
  if (head == "white") {
    if (!rest.empty()) throw std::invalid_argument("target '" + text + "': 'white' takes no parameter");
    t.kind = Kind::White;
  } else if (head == "checkerboard") {
    t.kind = Kind::Checkerboard;
    if (!rest.empty()) t.columns = parse_count(rest, text, "the number of squares across");
  } else if (head == "siemens") {
    t.kind = Kind::Siemens;
    if (!rest.empty()) t.spokes = parse_count(rest, text, "the number of spokes");
  } else if (head == "points") {
    t.kind = Kind::Points;
    t.columns = 7, t.rows = 5;
    if (!rest.empty()) {
      const std::size_t second = rest.find(':');
      const std::string grid = rest.substr(0, second);
      const std::size_t x = grid.find('x');
      if (x == std::string::npos)
        throw std::invalid_argument("target '" + text +
                                    "': expected points:COLUMNSxROWS[:RADIUS], e.g. points:7x5:0.004");
      t.columns = parse_count(grid.substr(0, x), text, "the number of columns");
      t.rows = parse_count(grid.substr(x + 1), text, "the number of rows");
      if (second != std::string::npos) {
        const std::string r = rest.substr(second + 1);
        std::size_t used = 0;
        double v = 0;
        try {
          v = std::stod(r, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != r.size() || !(v > 0 && v < 0.5))
          throw std::invalid_argument("target '" + text +
                                      "': the dot radius is a fraction of the width in (0, 0.5), got '" + r + "'");
        t.dot_radius = v;
      }
    }
  } else {
    throw std::invalid_argument("unknown target '" + text +
                                "': use white, checkerboard[:N], siemens[:N] or points[:CxR[:RADIUS]]");
  }
  return t;
}

std::string Target::describe() const {
  switch (kind) {
  case Kind::White: return "white";
  case Kind::Checkerboard: return "checkerboard:" + std::to_string(columns);
  case Kind::Siemens: return "siemens:" + std::to_string(spokes);
  case Kind::Points: {
    char r[32];
    std::snprintf(r, sizeof r, "%g", dot_radius);
    return "points:" + std::to_string(columns) + "x" + std::to_string(rows) + ":" + r;
  }
  }
  return "?";
}

double Target::radiance(double s, double t, double aspect) const {
  switch (kind) {
  case Kind::White: return 1.0;
  case Kind::Checkerboard: {
    // Squares of side 1/columns of the width, the pattern centred on the picture.
    const double side = 1.0 / columns;
    const long i = static_cast<long>(std::floor((s - 0.5) / side)),
               j = static_cast<long>(std::floor((t - 0.5) * aspect / side));
    return ((i + j) & 1) ? 0.0 : 1.0;
  }
  case Kind::Siemens: {
    // Centred, radius 0.48 of the shorter side, on white.
    const double x = s - 0.5, y = (t - 0.5) * aspect;
    const double radius = 0.48 * std::min(1.0, aspect);
    if (x * x + y * y > radius * radius) return 1.0;
    const double phase = (std::atan2(y, x) + std::numbers::pi) / (2 * std::numbers::pi) * (2 * spokes);
    return (static_cast<long>(std::floor(phase)) & 1) ? 1.0 : 0.0;
  }
  case Kind::Points: {
    // Dot centres at the cell centres of a columns × rows grid over the picture.
    const double ci = std::floor(s * columns), cj = std::floor(t * rows);
    const double dx = s - (ci + 0.5) / columns, dy = (t - (cj + 0.5) / rows) * aspect;
    return dx * dx + dy * dy <= dot_radius * dot_radius ? dot_radiance : 0.0;
  }
  }
  return 0.0;
}

} // namespace polyc::lens_image
