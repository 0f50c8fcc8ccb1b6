// What `polyc trace` and `polyc eval` share: the pipeline run for a ray table (the path from the
// command's input plane at its zoom position; for eval its expansion), and the table written
// back with the path's columns (x,y,dx,dy[,T,stop1_x,stop1_y,...],status). Header-only.
#pragma once
#include "opencl_eval.h"
#include "ray_command.h"

#include "compiler/driver/driver.h"
#include "compiler/paths/walk.h"
#include "compiler/poly/poly_system.h"
#include "polyc/polyc.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

namespace polyc::cli {

// The scene a ray table is traced or evaluated in: the path named (default: the image path)
// from the rays' input plane, every output a path has, nothing pruned; λ a variable over the
// table's range when the rows carry different wavelengths, else fixed.
inline driver::Options ray_pipeline(const RayCommandOptions& o, const RayInput& in, const std::string& path, int degree,
                                    bool expand) {
  driver::Options p;
  driver::SceneOverrides& s = p.scene;
  p.path = path.empty() ? POLYC_PATH_IMAGE : path;
  p.entrance_z = -o.input_plane;
  p.expand = expand;
  s.degree = degree;
  s.zoom = std::to_string(in.zoom);
  s.vary_zoom = false;
  s.parameterization = "vertex";
  s.lambda_nm = o.lambda_nm;
  s.vary_wavelength = false;
  s.sensor_direction = s.stop_passes = s.transmittance = true;
  s.jacobian = false;
  s.tolerance = 0.0;
  const optics::RayTable& table = in.table;
  if (table.has_lambda && !table.rows.empty()) {
    double lo = table.rows.front().lambda_nm, hi = lo;
    for (const auto& row : table.rows) lo = std::min(lo, row.lambda_nm), hi = std::max(hi, row.lambda_nm);
    if (hi > lo) s.band = {lo, hi};
    else s.lambda_nm = lo;
  }
  return p;
}

// The extra columns of a named path: T and the ray at each stop pass.
inline std::vector<std::string> path_columns(const paths::LightPath& path) {
  std::vector<std::string> c = {POLYC_OUTPUT_T};
  for (int k = 1; k <= path.stop_passes; ++k) {
    c.push_back(names::stop_output(k, 'x'));
    c.push_back(names::stop_output(k, 'y'));
  }
  return c;
}

// Exact: the tracer through every event, the Fresnel product, the stop passes; vignetting as
// `polyc trace` reports it (first semi-aperture passed outside).
inline void trace_path_rows(const paths::LightPath& path, const optics::RayTable& table, double lambda_nm,
                            std::ostream& out) {
  optics::RayCsvWriter writer(out, path_columns(path));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const optics::RayRow& row : table.rows) {
    paths::PathState<double> st;
    st.ray = row.ray;
    st.ray.direction = +1;
    const double lambda = table.has_lambda ? row.lambda_nm : lambda_nm;
    const paths::WalkStatus w = paths::walk(path, st, lambda, 0.0);
    std::vector<double> extra(size_t(1 + 2 * path.stop_passes), nan);
    if (!w.ok()) {
      writer.write({nan, nan, nan, nan, st.ray.direction}, optics::to_string(w.fatal), extra);
      continue;
    }
    extra[0] = st.transmittance;
    for (size_t k = 0; k < st.stops.size() && 2 * k + 2 < extra.size(); ++k) {
      extra[2 * k + 1] = st.stops[k].x;
      extra[2 * k + 2] = st.stops[k].y;
    }
    writer.write(st.ray, optics::to_string(w.vignetted), extra);
  }
}

// Polynomial: the path's expansion (outputs x, y, dx, dy, the stop passes, T: output_names order)
// at every row. A stop pass outside the stop radius reports vignetted:K. with_path_columns adds
// T and the stop passes to the table. opencl_device: evaluate there (opencl_eval.h) instead.
inline int eval_path_rows(const driver::Compilation& c, const optics::RayTable& table, bool with_path_columns,
                          std::ostream& out, const std::string* opencl_device = nullptr) {
  const paths::LightPath& path = c.paths.front();
  const poly::PolySystem& system = c.systems.front();
  const paths::ExpansionSetup& setup = c.setup;
  optics::RayCsvWriter writer(out, with_path_columns ? path_columns(path) : std::vector<std::string>{});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> values(system.outputs.size()), physical(setup.inputs.size());
  std::vector<double> stop_radius;
  for (const optics::Event& e : path.path.events)
    if (optics::is_stop_pass(e)) stop_radius.push_back(e.semi_aperture);
  std::vector<std::vector<double>> device_values; // every row on the OpenCL device first
  if (opencl_device) {
    try {
      device_values = eval_on_opencl(system, table_inputs(table, setup.inputs.size(), setup.layout.lambda),
                                     *opencl_device, true);
    } catch (const std::exception& e) {
      std::cerr << "polyc eval: error: " << e.what() << "\n";
      return kError;
    }
  }
  const std::size_t columns = with_path_columns ? std::size_t(1 + 2 * path.stop_passes) : 0;
  std::size_t row_index = 0;
  for (const optics::RayRow& row : table.rows) {
    const std::size_t r = row_index++;
    std::vector<double> extra(columns, nan);
    if (!optics::valid_direction(row.ray)) {
      writer.write({nan, nan, nan, nan, +1}, "bad-input", extra);
      continue;
    }
    physical[0] = row.ray.x;
    physical[1] = row.ray.y;
    physical[2] = row.ray.dx;
    physical[3] = row.ray.dy;
    if (setup.layout.lambda >= 0) physical[size_t(setup.layout.lambda)] = row.lambda_nm;
    if (device_values.empty()) poly::evaluate(system, physical.data(), values.data());
    else
      for (std::size_t k = 0; k < values.size(); ++k) values[k] = device_values[k][r];
    optics::TraceStatus status;
    for (int k = 0; k < path.stop_passes; ++k) {
      const double sx = values[4 + 2 * size_t(k)], sy = values[5 + 2 * size_t(k)];
      if (with_path_columns) {
        extra[1 + 2 * size_t(k)] = sx;
        extra[2 + 2 * size_t(k)] = sy;
      }
      const double radius = stop_radius[size_t(k)];
      if (status.ok() && radius > 0 && sx * sx + sy * sy > radius * radius)
        status = {optics::RayStatus::Vignetted, c.lens().stop_index, -1};
    }
    if (with_path_columns) extra[0] = values.back();
    writer.write({values[0], values[1], values[2], values[3], +1}, optics::to_string(status), extra);
  }
  return kOk;
}

} // namespace polyc::cli
