// Name-based binding of a path's interface to the renderer's batches.
#include "runtime/flare/path_binding.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace polyc::flare {

bool parse_ghost_name(const std::string& name, int& first, int& second) {
  int a = 0, b = 0, used = 0;
  if (std::sscanf(name.c_str(), "ghost_%d_%d%n", &a, &b, &used) == 2 &&
      used == static_cast<int>(name.size())) {
    first = a, second = b;
    return true;
  }
  return false;
}

PathBinding PathBinding::bind(const std::string& path, const std::vector<Input>& inputs,
                              const std::vector<std::string>& outputs,
                              const std::map<std::string, double>& fixed) {
  PathBinding b;
  b.info.name = path;
  parse_ghost_name(path, b.info.ghost_i, b.info.ghost_j);
  double sx = 0, sy = 0;
  int seen = 0;
  for (const Input& in : inputs) {
    static const char* const kRay[] = {"x", "y", "dx", "dy", "lambda"};
    const auto it = std::find(std::begin(kRay), std::end(kRay), in.name);
    if (it != std::end(kRay)) {
      const int k = static_cast<int>(it - std::begin(kRay));
      b.input_source.push_back(k);
      b.input_fixed.push_back(0.0);
      if (k < 4) seen |= 1 << k;
      if (k == 0) b.disc.center_x = in.offset, sx = in.scale;
      if (k == 1) b.disc.center_y = in.offset, sy = in.scale;
      if (k == 4) b.info.uses_wavelength = true;
    } else {
      const auto f = fixed.find(in.name);
      if (f == fixed.end())
        throw std::invalid_argument("path " + path + ": input '" + in.name +
                                    "' is not a ray variable and has no fixed value");
      b.input_source.push_back(-1);
      b.input_fixed.push_back(f->second);
    }
  }
  if (seen != 15) throw std::invalid_argument("path " + path + ": needs inputs x, y, dx, dy");
  b.disc.radius = std::max(std::abs(sx), std::abs(sy));
  b.outputs = outputs.size();
  for (std::size_t o = 0; o < outputs.size(); ++o) {
    const std::string& n = outputs[o];
    const int i = static_cast<int>(o);
    int pass = 0, used = 0;
    char axis = 0;
    if (n == "x") b.out_x = i;
    else if (n == "y") b.out_y = i;
    else if (n == "T") b.out_t = i;
    else if (std::sscanf(n.c_str(), "stop%d_%c%n", &pass, &axis, &used) == 2 &&
             used == static_cast<int>(n.size()) && pass >= 1 && pass <= kMaxStopPasses &&
             (axis == 'x' || axis == 'y')) {
      (axis == 'x' ? b.out_stop_x : b.out_stop_y)[pass - 1] = i;
      b.info.stop_passes = std::max(b.info.stop_passes, pass);
    }
  }
  if (b.out_x < 0 || b.out_y < 0) throw std::invalid_argument("path " + path + ": needs sensor outputs x and y");
  for (int s = 0; s < b.info.stop_passes; ++s)
    if (b.out_stop_x[s] < 0 || b.out_stop_y[s] < 0)
      throw std::invalid_argument("path " + path + ": stop pass " + std::to_string(s + 1) +
                                  " lacks its x or y output");
  return b;
}

std::vector<float*> PathBinding::route(const PathOutputs& out, float* scratch, std::size_t n) const {
  std::vector<float*> o(outputs, nullptr);
  o[std::size_t(out_x)] = out.sensor_x;
  o[std::size_t(out_y)] = out.sensor_y;
  if (out_t >= 0) o[std::size_t(out_t)] = out.transmittance;
  for (int s = 0; s < info.stop_passes; ++s) {
    o[std::size_t(out_stop_x[s])] = out.stop_x[s];
    o[std::size_t(out_stop_y[s])] = out.stop_y[s];
  }
  for (std::size_t k = 0; k < o.size(); ++k)
    if (!o[k]) o[k] = scratch + k * n;
  return o;
}

void PathBinding::finish(const PathOutputs& out, std::size_t n) const {
  if (out_t < 0) std::fill(out.transmittance, out.transmittance + n, 1.0f);
  for (std::size_t r = 0; r < n; ++r) {
    bool finite = std::isfinite(out.sensor_x[r]) && std::isfinite(out.sensor_y[r]) &&
                  std::isfinite(out.transmittance[r]);
    for (int s = 0; s < info.stop_passes; ++s)
      finite = finite && std::isfinite(out.stop_x[s][r]) && std::isfinite(out.stop_y[s][r]);
    out.valid[r] = finite ? 1 : 0;
  }
}

} // namespace polyc::flare
