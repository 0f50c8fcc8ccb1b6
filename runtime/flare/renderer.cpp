// Rendering in rounds of (path, tile) work items. Phase 1 evaluates the items of a round in
// parallel, each into its own splat list; phase 2 splats the lists in item order, each thread
// owning a band of rows. Every pixel thus sums its splats in the same order whatever the
// thread count, so the image is bit-identical for a seed.
#include "runtime/flare/renderer.h"

#include "runtime/flare/pupil_density.h"
#include "runtime/flare/raster.h"
#include "runtime/flare/rng.h"
#include "runtime/flare/spectral_weights.h"
#include "runtime/flare/worker_pool.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace polyc::flare {
namespace {

struct Splat {
  float px, py, radius; // pixels
  std::array<float, 3> rgb;
};

// How one path is sampled: a jittered nx × ny grid on the unit square, warped into the sampling
// rectangle by the path's PupilDensity; each pupil point traced at `lambdas` wavelengths.
struct PathPlan {
  std::size_t path = 0;
  EntranceDisc disc;
  std::uint32_t nx = 1, ny = 1;
  std::uint64_t strata = 1, tiles = 1;
  std::uint32_t lambdas = 1;  // wavelengths per pupil sample
  std::uint32_t per_tile = 1; // pupil strata per tile
  bool wavelength = false;
  PupilDensity density{0, 0, 1, 1};
};

// Random numbers come in streams of this many pupil strata (seeded by seed, path and block), so
// a sample is the same whatever the tile size, thread count or back end.
constexpr std::uint32_t kStreamBlock = 256;

// Through the iris at every stop pass, and no validity margin negative (PathInfo::margins).
bool passes_iris(const Iris& iris, const PathOutputs& o, const PathInfo& info, std::size_t r) {
  for (int p = 0; p < info.stop_passes; ++p)
    if (!iris.contains(o.stop_x[p][r], o.stop_y[p][r])) return false;
  for (int m = 0; m < info.margins; ++m)
    if (o.margin[m] && o.margin[m][r] < 0) return false;
  return true;
}

bool on_film(const FilmGeometry& film, double x, double y) {
  return std::abs(x) <= 0.5 * film.sensor_width_mm && std::abs(y) <= 0.5 * film.sensor_height_mm();
}

// The film grown by 2 % on each side: rays landing just outside still reach pixels through the
// filter, and the coarse grids above must not cut a ghost at the frame.
FilmGeometry near_film(const FilmGeometry& film) {
  FilmGeometry f = film;
  f.sensor_width_mm *= 1.04; // the height follows through the pitch
  return f;
}

} // namespace

// Per-worker buffers for one batch of rays.
struct FlareRenderer::Scratch {
  explicit Scratch(std::size_t n) {
    for (auto* v : {&x,   &y,   &dx,  &dy,         &lambda, &sx,    &sy,  &t,     &sx0,  &sy0, &sx1,
                    &sy1, &sx2, &sy2, &irradiance, &pdf,    &ratio, &red, &green, &blue, &luma})
      v->assign(n, 0.0f);
    valid.assign(n, 0);
    for (auto& m : margin) m.assign(n, 0.0f);
  }
  PathOutputs outputs() {
    PathOutputs o;
    o.sensor_x = sx.data(), o.sensor_y = sy.data(), o.transmittance = t.data();
    o.stop_x[0] = sx0.data(), o.stop_y[0] = sy0.data();
    o.stop_x[1] = sx1.data(), o.stop_y[1] = sy1.data();
    o.stop_x[2] = sx2.data(), o.stop_y[2] = sy2.data();
    o.valid = valid.data();
    for (int m = 0; m < kMaxMargins; ++m) o.margin[m] = margin[m].data();
    return o;
  }
  RayBatch batch(std::size_t n) const { return {n, x.data(), y.data(), dx.data(), dy.data(), lambda.data()}; }
  // Fills entry k with the light's ray through (x, y) at wavelength nm.
  void set_ray(std::size_t k, const Light& light, double px, double py, float nm) {
    const Light::EntranceRay r = light.ray_at(px, py);
    x[k] = float(px), y[k] = float(py), dx[k] = float(r.dx), dy[k] = float(r.dy);
    lambda[k] = nm;
    irradiance[k] = float(r.irradiance_factor);
  }
  std::vector<float> x, y, dx, dy, lambda, sx, sy, t, sx0, sy0, sx1, sy1, sx2, sy2, irradiance, pdf, ratio, red, green,
      blue, luma;
  std::vector<std::uint8_t> valid;
  std::vector<float> margin[kMaxMargins];
};

double RenderResult::total_flux() const {
  double f = 0;
  for (const PathStats& p : paths) f += p.flux;
  return f;
}

FlareRenderer::FlareRenderer(const PathEvaluator& lens, RenderSettings settings)
    : lens_(lens), settings_(std::move(settings)), pool_(std::make_unique<WorkerPool>(settings_.threads)) {
  if (settings_.tile == 0) settings_.tile = 1024;
  settings_.wavelengths_per_sample = std::clamp(settings_.wavelengths_per_sample, 1u, 64u);
  settings_.tile = std::max(settings_.tile, settings_.wavelengths_per_sample);
  settings_.pilot_grid = std::clamp(settings_.pilot_grid, 4, 256);
  if (settings_.samples == 0) throw std::invalid_argument("samples must be > 0");
  if (settings_.film.width <= 0 || settings_.film.height <= 0 || !(settings_.film.sensor_width_mm > 0))
    throw std::invalid_argument("film size must be positive");
  const int nodes = PupilDensity::kCells + 1;
  const std::size_t n = std::max({std::size_t(settings_.tile), std::size_t(settings_.pilot_grid) * settings_.pilot_grid,
                                  std::size_t(nodes) * nodes});
  for (int w = 0; w < pool_->size(); ++w) scratch_.push_back(std::make_unique<Scratch>(n));
}

FlareRenderer::~FlareRenderer() = default;

// The pilot: a coarse grid over the entrance disc at the band's ends and middle. The bounding
// box of the rays that pass the iris and land near the film (plus 1.5 cells) becomes the
// sampling rectangle; their transmittance sum is the flux estimate used for top-K.
PathStats FlareRenderer::pilot(std::size_t path, const Light& light, Scratch& s) const {
  const PathInfo& info = lens_.path(path);
  const EntranceDisc disc = settings_.entrance ? *settings_.entrance : lens_.entrance(path);
  PathStats st;
  st.path = path;
  st.name = info.name;
  st.rect_x0 = disc.center_x - disc.radius, st.rect_x1 = disc.center_x + disc.radius;
  st.rect_y0 = disc.center_y - disc.radius, st.rect_y1 = disc.center_y + disc.radius;

  const int g = settings_.pilot_grid;
  const double cell = 2.0 * disc.radius / g;
  const double left = disc.center_x - disc.radius, bottom = disc.center_y - disc.radius;
  std::vector<float> wavelengths = {static_cast<float>(0.5 * (light.spectrum.min_nm() + light.spectrum.max_nm()))};
  if (info.uses_wavelength)
    wavelengths = {static_cast<float>(light.spectrum.min_nm()), wavelengths[0],
                   static_cast<float>(light.spectrum.max_nm())};
  std::vector<std::pair<int, int>> cells;
  for (int j = 0; j < g; ++j)
    for (int i = 0; i < g; ++i) {
      const double ox = (i + 0.5) * cell - disc.radius, oy = (j + 0.5) * cell - disc.radius;
      if (ox * ox + oy * oy <= disc.radius * disc.radius) cells.emplace_back(i, j);
    }
  struct Box {
    int i0 = 1 << 30, i1 = -1, j0 = 1 << 30, j1 = -1;
    void add(int i, int j) { i0 = std::min(i0, i), i1 = std::max(i1, i), j0 = std::min(j0, j), j1 = std::max(j1, j); }
  } through, landing;
  const FilmGeometry near = near_film(settings_.film);
  const PathOutputs out = s.outputs();
  double flux = 0;
  // Dispersion: the film positions of the band's two ends, ray by ray (both landing near the film).
  std::vector<float> first_x(cells.size(), NAN), first_y(cells.size(), NAN);
  std::vector<double> flux_at;
  for (std::size_t l = 0; l < wavelengths.size(); ++l) {
    const float nm = wavelengths[l];
    const double flux_before = flux;
    for (std::size_t k = 0; k < cells.size(); ++k)
      s.set_ray(k, light, left + (cells[k].first + 0.5) * cell, bottom + (cells[k].second + 0.5) * cell, nm);
    lens_.evaluate(path, s.batch(cells.size()), out);
    for (std::size_t k = 0; k < cells.size(); ++k) {
      if (!out.valid[k] || !passes_iris(settings_.iris, out, info, k)) continue;
      through.add(cells[k].first, cells[k].second);
      if (on_film(near, out.sensor_x[k], out.sensor_y[k])) {
        landing.add(cells[k].first, cells[k].second);
        st.film_x0 = std::min(st.film_x0, double(out.sensor_x[k])),
        st.film_x1 = std::max(st.film_x1, double(out.sensor_x[k]));
        st.film_y0 = std::min(st.film_y0, double(out.sensor_y[k])),
        st.film_y1 = std::max(st.film_y1, double(out.sensor_y[k]));
      }
      if (on_film(settings_.film, out.sensor_x[k], out.sensor_y[k]))
        flux += std::max(0.0f, out.transmittance[k]) * s.irradiance[k];
      if (on_film(near, out.sensor_x[k], out.sensor_y[k])) {
        if (l == 0) first_x[k] = out.sensor_x[k], first_y[k] = out.sensor_y[k];
        else if (l + 1 == wavelengths.size() && std::isfinite(first_x[k]))
          st.dispersion_mm = std::max(st.dispersion_mm,
                                      double(std::hypot(out.sensor_x[k] - first_x[k], out.sensor_y[k] - first_y[k])));
      }
    }
    flux_at.push_back(flux - flux_before);
  }
  if (wavelengths.size() > 1 && flux > 0) {
    const double mean = flux / double(wavelengths.size());
    for (double f : flux_at) st.flux_spread = std::max(st.flux_spread, std::abs(f - mean) / mean);
  }
  st.pilot_flux = flux * cell * cell * light.illuminance_lux / double(wavelengths.size());
  if (!settings_.fit_domain) return st;
  // Nothing on the grid reached the film: keep the iris box (or, if nothing passed at all, the
  // whole disc) so that a ghost smaller than a grid cell is still found by the samples.
  const Box& box = landing.i1 >= 0 ? landing : through;
  if (box.i1 < 0) return st;
  const double margin = 1.5 * cell;
  st.rect_x0 = std::max(st.rect_x0, left + box.i0 * cell - margin);
  st.rect_x1 = std::min(st.rect_x1, left + (box.i1 + 1) * cell + margin);
  st.rect_y0 = std::max(st.rect_y0, bottom + box.j0 * cell - margin);
  st.rect_y1 = std::min(st.rect_y1, bottom + (box.j1 + 1) * cell + margin);
  return st;
}

// The path on the PupilDensity's node grid at the band's middle: footprints and liveness.
PupilDensity FlareRenderer::pupil_density(std::size_t path, const PathStats& st, const Light& light, Scratch& s) const {
  if (!settings_.importance && !settings_.adaptive_filter)
    return PupilDensity(st.rect_x0, st.rect_y0, st.rect_x1, st.rect_y1);
  constexpr int n = PupilDensity::kCells;
  const PathInfo& info = lens_.path(path);
  const float nm = static_cast<float>(0.5 * (light.spectrum.min_nm() + light.spectrum.max_nm()));
  std::size_t k = 0;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i, ++k)
      s.set_ray(k, light, st.rect_x0 + (st.rect_x1 - st.rect_x0) * i / n,
                st.rect_y0 + (st.rect_y1 - st.rect_y0) * j / n, nm);
  const PathOutputs out = s.outputs();
  lens_.evaluate(path, s.batch(k), out);
  const FilmGeometry near = near_film(settings_.film);
  std::vector<double> sx(k), sy(k);
  std::vector<std::uint8_t> live(k);
  for (std::size_t r = 0; r < k; ++r) {
    sx[r] = out.valid[r] ? out.sensor_x[r] : NAN;
    sy[r] = out.valid[r] ? out.sensor_y[r] : NAN;
    live[r] = out.valid[r] && passes_iris(settings_.iris, out, info, r) &&
              on_film(near, out.sensor_x[r], out.sensor_y[r]);
  }
  return PupilDensity(st.rect_x0, st.rect_y0, st.rect_x1, st.rect_y1, sx, sy, live, settings_.importance);
}

std::vector<PathStats> FlareRenderer::survey(const std::vector<std::size_t>& paths, const Light& light) {
  light.validate();
  for (std::size_t p : paths) {
    if (p >= lens_.path_count()) throw std::out_of_range("path index out of range");
    if (lens_.path(p).split_reflectance)
      throw std::invalid_argument("path " + lens_.path(p).name +
                                  ": its T leaves out the reflectances (T_refract, cos_r1, cos_r2); render it through "
                                  "an evaluator that computes them from the coatings");
    const EntranceDisc d = settings_.entrance ? *settings_.entrance : lens_.entrance(p);
    if (!(d.radius > 0) || !std::isfinite(d.radius) || !std::isfinite(d.center_x) || !std::isfinite(d.center_y))
      throw std::invalid_argument("path " + lens_.path(p).name + ": its entrance disc needs a finite radius > 0 mm");
  }
  std::vector<PathStats> out(paths.size());
  pool_->run(paths.size(), [&](std::size_t k, int worker) { out[k] = pilot(paths[k], light, *scratch_[worker]); });
  return out;
}

RenderResult FlareRenderer::render(const std::vector<std::size_t>& paths, const Light& light) {
  const auto start = std::chrono::steady_clock::now();
  if (settings_.method == RenderSettings::Method::Raster) {
    const double cpu0 = process_cpu_seconds();
    std::vector<PathStats> pilots = survey(paths, light);
    const double pilot = process_cpu_seconds() - cpu0;
    RenderResult r = render_raster(lens_, settings_, *pool_, std::move(pilots), light);
    r.raster_cpu.pilot = pilot;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  }
  RenderResult result;
  result.paths = survey(paths, light);
  const FilmGeometry& film = settings_.film;
  const SpectralWeights spectral(light.spectrum, light.illuminance_lux);

  std::vector<PathPlan> plans(paths.size());
  pool_->run(paths.size(), [&](std::size_t k, int worker) {
    PathPlan& p = plans[k];
    p.path = paths[k];
    p.disc = settings_.entrance ? *settings_.entrance : lens_.entrance(p.path);
    p.wavelength = lens_.path(p.path).uses_wavelength;
    p.lambdas = p.wavelength ? settings_.wavelengths_per_sample : 1u;
    // Whole stream blocks per tile, so the samples do not depend on the tile size.
    p.per_tile = std::max(1u, settings_.tile / p.lambdas);
    if (p.per_tile >= kStreamBlock) p.per_tile -= p.per_tile % kStreamBlock;
    const double n = std::ceil(double(settings_.samples) / p.lambdas); // pupil samples
    p.nx = static_cast<std::uint32_t>(std::max(1.0, std::round(std::sqrt(n))));
    p.ny = static_cast<std::uint32_t>(std::ceil(n / p.nx));
    p.strata = std::uint64_t(p.nx) * p.ny;
    p.tiles = (p.strata + p.per_tile - 1) / p.per_tile;
    p.density = pupil_density(p.path, result.paths[k], light, *scratch_[worker]);
    result.paths[k].samples = p.strata * p.lambdas;
  });

  struct Unit {
    std::size_t plan;
    std::uint64_t tile;
  };
  std::vector<Unit> units;
  for (std::size_t k = 0; k < plans.size(); ++k)
    for (std::uint64_t t = 0; t < plans[k].tiles; ++t) units.push_back({k, t});

  struct UnitResult {
    std::vector<Splat> splats;
    std::uint64_t rays = 0, through = 0, passed = 0;
    double flux = 0; // lux · pixel areas
  };
  const std::size_t round = std::max<std::size_t>(16, 8 * pool_->size());
  std::vector<UnitResult> slots(round);
  SplatPyramid pyramid(film.width, film.height);
  ProgressBar progress("polyflare", units.size(), settings_.progress);
  const double pixel_area = film.pixel_area_mm2();
  const std::array<double, 3> fixed_rgb = spectral.fixed_rgb();

  auto run_unit = [&](const Unit& u, UnitResult& res, Scratch& s) {
    const PathPlan& p = plans[u.plan];
    const PathInfo& info = lens_.path(p.path);
    const std::uint64_t first = u.tile * p.per_tile;
    Pcg32 rng = Pcg32::for_tile(settings_.seed, p.path, first / kStreamBlock);
    for (std::uint64_t k = 0; k < 3 * (first % kStreamBlock); ++k) rng.next(); // 3 per stratum
    const auto m = static_cast<std::uint32_t>(std::min<std::uint64_t>(p.per_tile, p.strata - first));
    const double r2 = p.disc.radius * p.disc.radius;
    std::size_t n = 0;
    for (std::uint32_t k = 0; k < m; ++k) {
      const std::uint64_t stratum = first + k;
      if (k > 0 && stratum % kStreamBlock == 0) rng = Pcg32::for_tile(settings_.seed, p.path, stratum / kStreamBlock);
      const double u1 = (double(stratum % p.nx) + rng.uniform()) / p.nx;
      const double v1 = (double(stratum / p.nx) + rng.uniform()) / p.ny;
      // Wavelengths (in CDF space): one in each 1/K of the band, sharing a random offset, so
      // each pupil point carries a roughly white set of colours and chroma noise stays low.
      const double u0 = rng.uniform();
      const PupilDensity::Point q = p.density.warp(u1, v1);
      const double ox = q.x - p.disc.center_x, oy = q.y - p.disc.center_y;
      if (ox * ox + oy * oy > r2) continue; // outside the entrance disc: no light there
      for (std::uint32_t l = 0; l < p.lambdas; ++l) {
        float nm = float(spectral.midpoint_nm());
        if (p.wavelength) {
          const SpectralWeights::Entry e = spectral.sample((l + u0) / p.lambdas);
          nm = float(e.nm);
          s.red[n] = float(e.rgb[0]), s.green[n] = float(e.rgb[1]), s.blue[n] = float(e.rgb[2]);
          s.luma[n] = float(e.y);
        } else {
          s.red[n] = float(fixed_rgb[0]), s.green[n] = float(fixed_rgb[1]);
          s.blue[n] = float(fixed_rgb[2]), s.luma[n] = float(spectral.fixed_y());
        }
        s.set_ray(n, light, q.x, q.y, nm);
        s.pdf[n] = float(q.pdf);
        s.ratio[n] = q.ratio;
        ++n;
      }
    }
    res.splats.clear();
    res.rays = n, res.through = 0, res.passed = 0, res.flux = 0;
    if (n == 0) return;
    const PathOutputs out = s.outputs();
    lens_.evaluate(p.path, s.batch(n), out);
    for (std::size_t r = 0; r < n; ++r) {
      if (!out.valid[r] || !passes_iris(settings_.iris, out, info, r)) continue;
      ++res.through;
      // Density correction: the sample stands for 1 / (pdf · strata) mm² of entrance plane,
      // shared by its `lambdas` wavelengths; dividing by the pixel area gives illuminance.
      const double pupil_area = 1.0 / (double(s.pdf[r]) * double(p.strata));
      const double weight = std::max(0.0f, out.transmittance[r]) * s.irradiance[r] * pupil_area / p.lambdas /
                            pixel_area;
      const double rgb[3] = {s.red[r], s.green[r], s.blue[r]}, y = s.luma[r];
      const double sx = out.sensor_x[r], sy = out.sensor_y[r];
      if (on_film(film, sx, sy)) {
        ++res.passed;
        res.flux += weight * y;
      }
      // Adaptive reconstruction: the sensor area this sample stands for is ratio · pupil_area.
      double radius = settings_.filter.radius;
      if (settings_.adaptive_filter && s.ratio[r] > 0)
        radius = std::clamp(std::sqrt(s.ratio[r] * pupil_area / pixel_area), radius,
                            std::max(radius, settings_.max_filter_radius));
      const double px = film.column(sx), py = film.row(sy), reach = radius + 1.0;
      if (!(px > -reach && px < film.width + reach && py > -reach && py < film.height + reach)) continue;
      res.splats.push_back({float(px),
                            float(py),
                            float(radius),
                            {float(weight * rgb[0]), float(weight * rgb[1]), float(weight * rgb[2])}});
    }
  };

  const int bands = pool_->size();
  for (std::size_t begin = 0; begin < units.size(); begin += round) {
    const std::size_t count = std::min(round, units.size() - begin);
    pool_->run(count, [&](std::size_t k, int worker) { run_unit(units[begin + k], slots[k], *scratch_[worker]); });
    pool_->run(bands, [&](std::size_t b, int) {
      for (std::size_t k = 0; k < count; ++k)
        for (const Splat& sp : slots[k].splats)
          pyramid.splat(sp.px, sp.py, sp.radius, sp.rgb, settings_.filter.kind, int(b), bands);
    });
    for (std::size_t k = 0; k < count; ++k) {
      PathStats& st = result.paths[units[begin + k].plan];
      st.rays += slots[k].rays;
      st.through += slots[k].through;
      st.passed += slots[k].passed;
      st.flux += slots[k].flux * pixel_area;
      result.rays += slots[k].rays;
    }
    progress.update(begin + count);
  }
  progress.finish();
  result.image = pyramid.resolve();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::vector<std::size_t> brightest_paths(const std::vector<PathStats>& survey, std::size_t k) {
  std::vector<std::size_t> order(survey.size());
  std::iota(order.begin(), order.end(), 0);
  // Ties broken by evaluator index so the choice is deterministic.
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return survey[a].pilot_flux > survey[b].pilot_flux; });
  order.resize(std::min(k, order.size()));
  std::vector<std::size_t> paths;
  for (std::size_t i : order) paths.push_back(survey[i].path);
  std::sort(paths.begin(), paths.end());
  return paths;
}

} // namespace polyc::flare
