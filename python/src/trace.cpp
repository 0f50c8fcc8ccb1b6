// polyc.trace: the exact sequential tracer along a light path, ray by ray, as `polyc trace --path`
// does it (tools/polyc/path_rays.h): the paths stage builds the path from the input plane, then
// paths::walk gives the ray at the sensor, the Fresnel product T, each stop pass and the status.
#include "arrays.h"
#include "lens.h"
#include "paths.h"

#include "compiler/driver/driver.h"
#include "compiler/optics/status.h"
#include "compiler/paths/walk.h"
#include "polyc/polyc.h"

#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <thread>

namespace polyc::python {

namespace nb = nanobind;
using namespace nb::literals;

std::pair<int, int> ghost_pair(const std::string& name) {
  int i = 0, j = 0, used = 0;
  if (polyc_parse_ghost_path(name.c_str(), &i, &j)) return {i, j};
  if (std::sscanf(name.c_str(), "ghost:%d,%d%n", &i, &j, &used) == 2 && name[std::size_t(used)] == 0 && i >= 1 &&
      j >= 1)
    return {i, j};
  throw nb::value_error(("unknown light path '" + name + "': expected image, ghost_I_J or ghost:I,J").c_str());
}

std::string driver_path(const std::string& name) {
  if (name == POLYC_PATH_IMAGE) return name;
  const auto [i, j] = ghost_pair(name);
  return "ghost:" + std::to_string(i) + "," + std::to_string(j);
}

namespace {

// The scene of `polyc trace`: the path from the input plane (mm in front of the first vertex)
// at a fixed zoom position, every output a path has; nothing is expanded.
driver::Options trace_options(const std::string& path, int zoom, double input_plane, double lambda_nm) {
  driver::Options p;
  p.path = driver_path(path);
  p.entrance_z = -input_plane;
  p.expand = false;
  p.scene.degree = 1;
  p.scene.zoom = std::to_string(zoom);
  p.scene.vary_zoom = false;
  p.scene.parameterization = "vertex";
  p.scene.lambda_nm = lambda_nm;
  p.scene.vary_wavelength = false;
  p.scene.sensor_direction = p.scene.stop_passes = p.scene.transmittance = true;
  p.scene.jacobian = false;
  p.scene.tolerance = 0.0;
  return p;
}

// Rays [begin, end) through `path`; columns: x, y, dx, dy, T, stop1_x, stop1_y, ...
void trace_rows(const paths::LightPath& path, const double* const* in, const double* lambda, double lambda_nm,
                double* const* out, std::int32_t* status, std::int32_t* surface, std::size_t begin, std::size_t end) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t columns = 5 + 2 * std::size_t(path.stop_passes);
  for (std::size_t r = begin; r < end; ++r) {
    paths::PathState<double> st;
    st.ray.x = in[0][r];
    st.ray.y = in[1][r];
    st.ray.dx = in[2][r];
    st.ray.dy = in[3][r];
    st.ray.direction = +1;
    const paths::WalkStatus w = paths::walk(path, st, lambda ? lambda[r] : lambda_nm, 0.0);
    const optics::TraceStatus& s = w.ok() ? w.vignetted : w.fatal;
    status[r] = std::int32_t(s.status);
    surface[r] = s.status == optics::RayStatus::Ok || s.surface < 0 ? 0 : s.surface + 1;
    if (!w.ok()) {
      for (std::size_t c = 0; c < columns; ++c) out[c][r] = nan;
      continue;
    }
    out[0][r] = st.ray.x;
    out[1][r] = st.ray.y;
    out[2][r] = st.ray.dx;
    out[3][r] = st.ray.dy;
    out[4][r] = st.transmittance;
    for (std::size_t k = 0; k < std::size_t(path.stop_passes); ++k) {
      out[5 + 2 * k][r] = k < st.stops.size() ? st.stops[k].x : nan;
      out[6 + 2 * k][r] = k < st.stops.size() ? st.stops[k].y : nan;
    }
  }
}

nb::dict trace(const Lens& lens, const AnyArray& x, const AnyArray& y, const AnyArray& dx, const AnyArray& dy,
               std::optional<AnyArray> lambda, double lambda_nm, const std::string& path, int zoom, double input_plane,
               int threads) {
  const std::size_t n = x.shape(0);
  check_length(y, n, "y");
  check_length(dx, n, "dx");
  check_length(dy, n, "dy");
  const double* in[4] = {data_as<double>(x, "x"), data_as<double>(y, "y"), data_as<double>(dx, "dx"),
                         data_as<double>(dy, "dy")};
  const double* lambdas = nullptr;
  if (lambda) {
    check_length(*lambda, n, "lambda_nm");
    lambdas = data_as<double>(*lambda, "lambda_nm");
  }
  driver::Compilation c;
  {
    nb::gil_scoped_release release;
    c = driver::compile(*lens.file, trace_options(path, zoom, input_plane, lambda_nm));
  }
  const paths::LightPath& selected = c.paths.front();
  std::vector<std::string> names = {POLYC_OUTPUT_X, POLYC_OUTPUT_Y, POLYC_OUTPUT_DX, POLYC_OUTPUT_DY, POLYC_OUTPUT_T};
  for (int k = 1; k <= selected.stop_passes; ++k) {
    names.push_back(names::stop_output(k, 'x'));
    names.push_back(names::stop_output(k, 'y'));
  }
  std::vector<std::vector<double>> columns(names.size(), std::vector<double>(n));
  std::vector<std::int32_t> status(n), surface(n);
  std::vector<double*> out;
  for (auto& col : columns) out.push_back(col.data());
  {
    nb::gil_scoped_release release;
    unsigned workers = threads > 0 ? unsigned(threads) : std::max(1u, std::thread::hardware_concurrency());
    workers = unsigned(std::min<std::size_t>(workers, std::max<std::size_t>(1, n / 4096)));
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < workers; ++t)
      pool.emplace_back([&, t] {
        trace_rows(selected, in, lambdas, lambda_nm, out.data(), status.data(), surface.data(), n * t / workers,
                   n * (t + 1) / workers);
      });
    for (auto& th : pool) th.join();
  }
  nb::dict result;
  for (std::size_t k = 0; k < names.size(); ++k) result[names[k].c_str()] = to_numpy(std::move(columns[k]));
  result["status"] = to_numpy(std::move(status));
  result["status_surface"] = to_numpy(std::move(surface));
  return result;
}

} // namespace

void bind_trace(nb::module_& m) {
  m.def("_trace", &trace, "lens"_a, "x"_a, "y"_a, "dx"_a, "dy"_a, "lambda"_a.none(), "lambda_nm"_a, "path"_a, "zoom"_a,
        "input_plane"_a, "threads"_a);
  m.def(
      "status_text",
      [](int status, int surface) {
    if (status < 0 || status > int(optics::RayStatus::Backwards))
      throw nb::value_error(("unknown ray status code " + std::to_string(status)).c_str());
    return optics::to_string({optics::RayStatus(status), surface - 1, -1});
      },
      "status"_a, "surface"_a,
      "The command line's status text of a code and its 1-based surface: ok, vignetted:K, missed:K, tir:K, "
      "backward:K, bad-input.");
}

} // namespace polyc::python
