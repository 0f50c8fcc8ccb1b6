// polyc.flare: the lens flare of a point light, as polyflare renders it — the paths through
// flare_lens (tools/polyflare: the pipeline with the flare's scene, JIT-compiled), drawn by the
// renderer of runtime/flare — returned as an H x W x 3 array (linear Rec.709, sensor lux).
#include "arrays.h"
#include "lens.h"
#include "paths.h"

#include "runtime/flare/renderer.h"
#include "tools/polyflare/flare_lens.h"

#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cmath>
#include <numeric>

namespace polyc::python {

namespace nb = nanobind;
using namespace nb::literals;

namespace {

NumpyArray<double> flare(const Lens& lens, std::pair<double, double> light_dir, int width, std::optional<int> height,
                         std::uint64_t samples, int degree, const std::string& ghosts, bool direct,
                         const std::string& spectrum, double light_distance, double illuminance,
                         std::optional<std::string> fit, std::optional<double> sensor_width,
                         std::optional<double> iris_radius, std::uint64_t seed, int threads, const std::string& method,
                         int grid, const std::string& field_map, std::size_t fit_flops, int fit_degree,
                         std::optional<std::string> clip_surfaces, double coarse_film, double coarse_peak) {
  using namespace flare;
  using namespace flare::tool;
  Light light;
  light.dx = light_dir.first;
  light.dy = light_dir.second;
  light.distance_mm = light_distance;
  light.spectrum = Spectrum::parse(spectrum);
  light.illuminance_lux = illuminance;
  light.validate();
  const Sensor& sensor = lens.lens().sensor;
  const double film_width_mm = sensor_width.value_or(sensor.width);
  const int rows = height.value_or(std::max(1, int(std::lround(width * sensor.height / sensor.width))));
  if (width < 1 || width > 16384 || rows < 1 || rows > 16384)
    throw nb::value_error("image size must be 1..16384 pixels a side");
  if (samples < 1) throw nb::value_error("samples must be at least 1");
  if (method != "raster" && method != "random")
    throw nb::value_error(("method '" + method + "': expected 'raster' (polyflare's default) or 'random'").c_str());
  if (grid < 1 || grid > 4096) throw nb::value_error("grid must be 1..4096 cells a side");
  if (!(coarse_film >= 0 && coarse_film <= 1e4)) throw nb::value_error("coarse_film must be 0..10000 pixels (0: off)");
  if (!(coarse_peak >= 0)) throw nb::value_error("coarse_peak must be >= 0 (a fraction of the light's illuminance)");

  FlareLensOptions o; // polyflare's defaults but for what the arguments say
  o.degree = degree;
  o.ghosts = ghosts != "none";
  o.image_path = direct;
  if (!o.ghosts && !o.image_path) throw nb::value_error("ghosts='none' without direct=True leaves nothing to render");
  if (o.ghosts && ghosts != "all") {
    const GhostSelection selection = parse_ghost_selection(ghosts);
    if (selection.top > 0) throw nb::value_error("ghosts: 'all', 'none' or 'I,J[,I,J...]'");
    o.ghost_list = selection.pairs;
  }
  if (light.spectrum.is_lines() && light.spectrum.points().size() == 1) {
    o.vary_wavelength = false; // monochromatic: nothing to vary
    o.lambda_nm = light.spectrum.points().front().first;
  }
  o.threads = threads;
  o.fit = fit.value_or("");
  parse_clip_surfaces(clip_surfaces.value_or(""), o);
  if (fit_flops > 0 && o.fit.empty())
    throw nb::value_error("fit_flops chooses the terms of a fit: give fit='lsq' or fit='minimax' as well");
  if (fit_degree < 1 || fit_degree > 15) throw nb::value_error("fit_degree must be 1..15");
  o.fit_flops = fit_flops;
  o.fit_degree = fit_degree;
  o.field_map = field_map; // checked by load_flare_lens
  o.light = light;
  o.iris_radius = iris_radius.value_or(0.0);
  o.sensor_width_mm = film_width_mm;

  nb::gil_scoped_release release;
  std::unique_ptr<FlareLens> fl = load_flare_lens(*lens.file, lens.origin, o);
  RenderSettings rs;
  rs.film.width = width;
  rs.film.height = rows;
  rs.film.sensor_width_mm = film_width_mm;
  rs.iris = iris_radius ? flare::Iris(*iris_radius, fl->iris().blades(), fl->iris().rotation_deg()) : fl->iris();
  rs.method = method == "raster" ? RenderSettings::Method::Raster : RenderSettings::Method::Random;
  rs.raster_grid = grid;
  rs.raster_coarse_px = coarse_film;
  rs.raster_coarse_peak = coarse_peak;
  rs.samples = samples;
  rs.seed = seed;
  rs.threads = threads;
  FlareRenderer renderer(*fl->evaluator, rs);
  std::vector<std::size_t> paths(fl->evaluator->path_count());
  std::iota(paths.begin(), paths.end(), std::size_t(0));
  RenderResult result = renderer.render(paths, light);
  nb::gil_scoped_acquire acquire;
  return to_numpy(std::move(result.image.data()), {std::size_t(rows), std::size_t(width), 3});
}

} // namespace

void bind_flare(nb::module_& m) {
  m.def("_flare", &flare, "lens"_a, "light_dir"_a, "width"_a, "height"_a.none(), "samples"_a, "degree"_a, "ghosts"_a,
        "direct"_a, "spectrum"_a, "light_distance"_a, "illuminance"_a, "fit"_a.none(), "sensor_width"_a.none(),
        "iris_radius"_a.none(), "seed"_a, "threads"_a, "method"_a, "grid"_a, "field_map"_a, "fit_flops"_a,
        "fit_degree"_a, "clip_surfaces"_a.none(), "coarse_film"_a, "coarse_peak"_a);
}

} // namespace polyc::python
