// Name-based binding of a path's interface to the renderer's batches.
#include "runtime/flare/path_binding.h"

#include "polyc/polyc.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace polyc::flare {

namespace {
// A field map's pair stands where dx, dy stand: the direction, converted per ray (field_map − 1).
const char* const kField[][2] = {{POLYC_INPUT_THETA_X, POLYC_INPUT_THETA_Y},
                                 {POLYC_INPUT_STEREO_X, POLYC_INPUT_STEREO_Y},
                                 {POLYC_INPUT_EQUISOLID_X, POLYC_INPUT_EQUISOLID_Y}};
} // namespace

bool is_validity_output(const std::string& n) {
  return n.rfind("aperture", 0) == 0 || n.rfind("domain", 0) == 0 || n.rfind("radicand", 0) == 0 ||
         n.rfind("order", 0) == 0;
}
bool is_ratio_validity(const std::string& n) { return n.rfind("aperture", 0) == 0 || n.rfind("domain", 0) == 0; }

const char* PathBinding::field_input() const { return field_map == 0 ? POLYC_INPUT_DX : kField[field_map - 1][0]; }

PathBinding PathBinding::bind(const std::string& path, const std::vector<Input>& inputs,
                              const std::vector<std::string>& outputs, const std::map<std::string, double>& fixed) {
  PathBinding b;
  b.info.name = path;
  b.inputs = inputs;
  b.output_names = outputs;
  polyc_parse_ghost_path(path.c_str(), &b.info.ghost_i, &b.info.ghost_j);
  double sx = 0, sy = 0;
  int seen = 0;
  std::string field_y = POLYC_INPUT_DY;
  for (const Input& in : inputs) {
    static const char* const kRay[] = {POLYC_INPUT_X, POLYC_INPUT_Y, POLYC_INPUT_DX, POLYC_INPUT_DY,
                                       POLYC_INPUT_LAMBDA};
    int k = -1;
    const auto it = std::find(std::begin(kRay), std::end(kRay), in.name);
    if (it != std::end(kRay)) k = static_cast<int>(it - std::begin(kRay));
    for (const auto& pair : kField)
      for (int axis = 0; axis < 2; ++axis)
        if (in.name == pair[axis]) {
          k = 2 + axis;
          if (axis == 0) b.field_map = int(&pair - kField) + 1;
          else field_y = pair[1];
        }
    if (in.name == POLYC_INPUT_STOP_X || in.name == POLYC_INPUT_STOP_Y)
      throw std::invalid_argument(
          "path " + path + ": input '" + in.name +
          "' is the ray's position on the aperture stop (a fit with --fit-plane stop); the flare renderer "
          "samples its rays on the entrance plane and cannot bind it: fit on the entrance plane (no --fit-plane "
          "stop; --field-map and --fit-flops work there)");
    if (k >= 0) {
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
  if (seen != 15)
    throw std::invalid_argument("path " + path +
                                ": needs inputs x, y and the direction (dx, dy, or one field map's pair)");
  const std::string expected_y = b.field_coordinates() ? kField[b.field_map - 1][1] : POLYC_INPUT_DY;
  if (field_y != expected_y)
    throw std::invalid_argument("path " + path + ": direction inputs '" + b.field_input() + "' and '" + field_y +
                                "' are of two different coordinates (expected '" + expected_y + "')");
  b.disc.radius = std::max(std::abs(sx), std::abs(sy));
  b.outputs = outputs.size();
  for (std::size_t o = 0; o < outputs.size(); ++o) {
    const std::string& n = outputs[o];
    const int i = static_cast<int>(o);
    int pass = 0;
    char axis = 0;
    if (n == POLYC_OUTPUT_X) b.out_x = i;
    else if (n == POLYC_OUTPUT_Y) b.out_y = i;
    else if (n == POLYC_OUTPUT_T || n == POLYC_OUTPUT_T_REFRACT) b.out_t = i;
    else if (n == POLYC_OUTPUT_COS_REFLECT1) b.out_cos[0] = i;
    else if (n == POLYC_OUTPUT_COS_REFLECT2) b.out_cos[1] = i;
    else if (is_validity_output(n)) {
      if (b.info.margins == kMaxMargins)
        throw std::invalid_argument("path " + path + ": more than " + std::to_string(kMaxMargins) +
                                    " validity outputs (aperture/domain/radicand/order); clip fewer surfaces");
      b.margin_aperture[b.info.margins] = is_ratio_validity(n);
      b.out_margin[b.info.margins++] = i;
    } else if (polyc_parse_stop_output(n.c_str(), &pass, &axis) && pass <= kMaxStopPasses) {
      (axis == 'x' ? b.out_stop_x : b.out_stop_y)[pass - 1] = i;
      b.info.stop_passes = std::max(b.info.stop_passes, pass);
    }
  }
  const bool refract_only = b.out_t >= 0 && outputs[std::size_t(b.out_t)] == POLYC_OUTPUT_T_REFRACT;
  if (refract_only != (b.out_cos[0] >= 0 && b.out_cos[1] >= 0))
    throw std::invalid_argument("path " + path + ": " + POLYC_OUTPUT_T_REFRACT + " needs " + POLYC_OUTPUT_COS_REFLECT1 +
                                " and " + POLYC_OUTPUT_COS_REFLECT2 + " (and they need it)");
  b.info.split_reflectance = refract_only;
  if (b.out_x < 0 || b.out_y < 0) throw std::invalid_argument("path " + path + ": needs sensor outputs x and y");
  for (int s = 0; s < b.info.stop_passes; ++s)
    if (b.out_stop_x[s] < 0 || b.out_stop_y[s] < 0)
      throw std::invalid_argument("path " + path + ": stop pass " + std::to_string(s + 1) + " lacks its x or y output");
  return b;
}

namespace {
// (a, b) = g(θ) / sin θ · (dx, dy) as polyc_field_coordinates (polyc.h) gives them, in float and
// with the map fixed for the whole batch: no name lookup and no double divisions per ray (the
// kernels read float anyway; tested against polyc_field_coordinates to float's rounding).
template <int Map> void to_field(const float* dx, const float* dy, float* a, float* b, std::size_t n) {
  for (std::size_t r = 0; r < n; ++r) {
    const float s2 = dx[r] * dx[r] + dy[r] * dy[r], c = std::sqrt(std::max(0.0f, 1.0f - s2));
    float k;
    if constexpr (Map == 2) k = 2.0f / (1.0f + c);
    else if constexpr (Map == 3) k = std::sqrt(2.0f / (1.0f + c));
    else {
      const float s = std::sqrt(s2);
      k = s < 1e-4f ? 1.0f + s2 / 6.0f : std::atan2(s, c) / s;
    }
    a[r] = k * dx[r], b[r] = k * dy[r];
  }
}
} // namespace

std::array<const float*, 5> PathBinding::ray_components(const RayBatch& rays, std::vector<float>& scratch) const {
  std::array<const float*, 5> c = {rays.x, rays.y, rays.dx, rays.dy, rays.lambda_nm};
  if (!field_coordinates()) return c;
  const std::size_t n = rays.count;
  scratch.resize(2 * n);
  float *a = scratch.data(), *bb = scratch.data() + n;
  if (field_map == 1) to_field<1>(rays.dx, rays.dy, a, bb, n);
  else if (field_map == 2) to_field<2>(rays.dx, rays.dy, a, bb, n);
  else to_field<3>(rays.dx, rays.dy, a, bb, n);
  c[2] = a, c[3] = bb;
  return c;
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
  for (int r = 0; r < 2; ++r)
    if (out_cos[r] >= 0 && out.reflection_cos[r]) o[std::size_t(out_cos[r])] = out.reflection_cos[r];
  for (int m = 0; m < info.margins; ++m)
    if (out.margin[m]) o[std::size_t(out_margin[m])] = out.margin[m];
  for (std::size_t k = 0; k < o.size(); ++k)
    if (!o[k]) o[k] = scratch + k * n;
  return o;
}

void PathBinding::finish(const PathOutputs& out, std::size_t n) const {
  if (out_t < 0) std::fill(out.transmittance, out.transmittance + n, 1.0f);
  for (int m = 0; m < info.margins; ++m)
    if (out.margin[m] && margin_aperture[m])
      for (std::size_t r = 0; r < n; ++r) out.margin[m][r] = 1.0f - out.margin[m][r];
  // Output by output into `valid` (its byte stores would otherwise make every pointer of `out`
  // reload per ray).
  std::uint8_t* valid = out.valid;
  const float *sx = out.sensor_x, *sy = out.sensor_y, *t = out.transmittance;
  for (std::size_t r = 0; r < n; ++r) valid[r] = std::isfinite(sx[r]) && std::isfinite(sy[r]) && std::isfinite(t[r]);
  auto also_finite = [&](const float* v) {
    for (std::size_t r = 0; r < n; ++r) valid[r] = valid[r] && std::isfinite(v[r]);
  };
  for (int s = 0; s < info.stop_passes; ++s) also_finite(out.stop_x[s]), also_finite(out.stop_y[s]);
  for (int m = 0; m < info.margins; ++m)
    if (out.margin[m]) also_finite(out.margin[m]);
}

std::string to_text(const PathBinding& b) {
  // A field map's inputs are both made from (dx, dy): say so, with the map.
  static const char* const kMapName[] = {"cosines", "equidistant", "stereographic", "equisolid"};
  const std::string map = kMapName[b.field_map];
  const std::string source_x = b.field_coordinates() ? map + " field x of the ray's (dx, dy)" : "ray dx";
  const std::string source_y = b.field_coordinates() ? map + " field y of the ray's (dx, dy)" : "ray dy";
  const char* const kSource[] = {"ray x", "ray y", source_x.c_str(), source_y.c_str(), "ray wavelength"};
  std::string s = "path " + b.info.name;
  if (b.info.ghost_i > 0)
    s += " (ghost: reflects at surface " + std::to_string(b.info.ghost_j) + ", then " + std::to_string(b.info.ghost_i) +
         ")";
  s += "\n";
  char line[256];
  for (std::size_t k = 0; k < b.inputs.size(); ++k) {
    const PathBinding::Input& in = b.inputs[k];
    const int source = b.input_source[k];
    std::snprintf(line, sizeof line, "  input %-8s <- %s, normalized (p - %g) / %g\n", in.name.c_str(),
                  source >= 0 ? kSource[source] : ("fixed " + std::to_string(b.input_fixed[k])).c_str(), in.offset,
                  in.scale);
    s += line;
  }
  auto output = [&](int index, const std::string& what) {
    if (index >= 0) s += "  output " + b.output_names[std::size_t(index)] + " -> " + what + "\n";
  };
  output(b.out_x, "sensor x");
  output(b.out_y, "sensor y");
  for (int p = 0; p < b.info.stop_passes; ++p) {
    output(b.out_stop_x[p], "stop pass " + std::to_string(p + 1) + " x (iris test)");
    output(b.out_stop_y[p], "stop pass " + std::to_string(p + 1) + " y (iris test)");
  }
  s += b.out_t >= 0
           ? "  output " + b.output_names[std::size_t(b.out_t)] +
                 (b.info.split_reflectance ? " -> transmittance without the reflectances\n" : " -> transmittance\n")
           : "  transmittance 1 (no T output)\n";
  for (int r = 0; r < 2; ++r)
    output(b.out_cos[r], std::string("cos of incidence at the ") + (r == 0 ? "first" : "second") + " reflection");
  for (int m = 0; m < b.info.margins; ++m)
    output(b.out_margin[m], b.margin_aperture[m] ? "validity margin 1 - v (semi-aperture / surface rim clip)"
                                                 : "validity margin v (TIR / surface order clip)");
  std::snprintf(line, sizeof line, "  entrance disc: centre (%g, %g) mm, radius %g mm\n", b.disc.center_x,
                b.disc.center_y, b.disc.radius);
  return s + line;
}

} // namespace polyc::flare
