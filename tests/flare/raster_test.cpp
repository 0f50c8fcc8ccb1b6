// The grid rasterizer (raster.h) and its exact-coverage film: polygon coverage against
// analytic areas, iris clipping of a cell exactly, energy against closed form and the random
// renderer, folded cells, determinism, and a real lens against exact tracing.
#include "frontend/coatings.h"
#include "runtime/flare/coverage_film.h"
#include "runtime/flare/path_binding.h"
#include "runtime/flare/raster.h"
#include "runtime/flare/renderer.h"
#include "runtime/flare/worker_pool.h"
#include "synthetic_lens.h"
#include "tools/polyflare/flare_lens.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace polyc::flare;
using namespace polyc::flare::test;

namespace {

RenderSettings raster_settings(int grid = 32) {
  RenderSettings s;
  s.film.width = 360, s.film.height = 240, s.film.sensor_width_mm = 36.0; // 0.1 mm pixels
  s.iris = Iris(10.0);
  s.method = RenderSettings::Method::Raster;
  s.raster_grid = grid;
  s.threads = 2;
  s.raster_coarse_px = 0;       // full resolution unless a test asks for the coarse film
  s.raster_coarse_peak = 1e300; // and then every item by its cell size alone
  return s;
}

Light white_light(double dx = 0.0, double dy = 0.0) {
  Light l;
  l.dx = dx, l.dy = dy;
  l.spectrum = Spectrum::blackbody(6504);
  return l;
}

double luminance_flux(const Image& im, const FilmGeometry& film) {
  const auto s = im.sum();
  return (0.2126 * s[0] + 0.7152 * s[1] + 0.0722 * s[2]) * film.pixel_area_mm2();
}

Image binned(const Image& im, int b) {
  Image out(im.width() / b, im.height() / b);
  for (int j = 0; j < out.height() * b; ++j)
    for (int i = 0; i < out.width() * b; ++i)
      for (int c = 0; c < 3; ++c) out.pixel(i / b, j / b)[c] += im.pixel(i, j)[c];
  return out;
}

// sensor_x = k (x - x³ / (3 c²)) folds at |x| = c (the Jacobian changes sign): a caustic line.
class FoldedLens : public PathEvaluator {
public:
  FoldedLens() {
    info_.name = "ghost_1_2";
    info_.stop_passes = 1;
  }
  std::size_t path_count() const override { return 1; }
  const PathInfo& path(std::size_t) const override { return info_; }
  EntranceDisc entrance(std::size_t) const override { return {0, 0, 20}; }
  std::string describe() const override { return "folded"; }
  void evaluate(std::size_t, const RayBatch& r, const PathOutputs& o) const override {
    for (std::size_t k = 0; k < r.count; ++k) {
      const double x = r.x[k];
      o.sensor_x[k] = float(-0.8 * (x - x * x * x / (3 * 25.0)));
      o.sensor_y[k] = float(-0.5 * r.y[k]);
      o.stop_x[0][k] = r.x[k], o.stop_y[0][k] = r.y[k];
      o.transmittance[k] = 0.01f;
      o.valid[k] = 1;
    }
  }

private:
  PathInfo info_;
};

// A ghost ten times the frame, curved (so refinement changes its cells): sensor = 5 × entrance
// + cubic terms, the stop at the entrance position.
class HugeCurvedGhost : public PathEvaluator {
public:
  HugeCurvedGhost() {
    info_.name = "ghost_1_2";
    info_.stop_passes = 1;
  }
  std::size_t path_count() const override { return 1; }
  const PathInfo& path(std::size_t) const override { return info_; }
  EntranceDisc entrance(std::size_t) const override { return {0, 0, 12}; }
  std::string describe() const override { return "huge curved"; }
  void evaluate(std::size_t, const RayBatch& r, const PathOutputs& o) const override {
    for (std::size_t k = 0; k < r.count; ++k) {
      const double x = r.x[k], y = r.y[k];
      o.sensor_x[k] = float(5 * x + 0.03 * x * x * x + 0.02 * x * y * y);
      o.sensor_y[k] = float(5 * y + 0.04 * x * x * y);
      o.stop_x[0][k] = r.x[k], o.stop_y[0][k] = r.y[k];
      o.transmittance[k] = float(0.01 * (1 + 0.002 * (x * x + y * y)));
      o.valid[k] = 1;
    }
  }

private:
  PathInfo info_;
};

} // namespace

namespace {

// The fraction of pixel (i, j) inside the convex polygon poly[0..2n), from kSub² points per pixel.
double point_coverage(const float* poly, int n, int i, int j) {
  auto inside = [&](double x, double y) {
    double s = 0;
    for (int k = 0; k < n; ++k) {
      const int m = (k + 1) % n;
      const double c = (poly[2 * m] - poly[2 * k]) * (y - poly[2 * k + 1]) -
                       (poly[2 * m + 1] - poly[2 * k + 1]) * (x - poly[2 * k]);
      if (k == 0) s = c;
      else if ((c > 0) != (s > 0)) return false;
    }
    return true;
  };
  constexpr int kSub = 256;
  int hits = 0;
  for (int b = 0; b < kSub; ++b)
    for (int a = 0; a < kSub; ++a) hits += inside(i + (a + 0.5) / kSub, j + (b + 0.5) / kSub);
  return double(hits) / (kSub * kSub);
}

} // namespace

TEST_CASE("Coverage film: shallow edges span many pixels of a row exactly; bands add up bit for bit", "[raster]") {
  // A thin triangle whose long edges cross up to 9 pixels within one row (the closed-form ramp),
  // partly left of the frame, against supersampled point coverage (256² points per pixel).
  const float tri[] = {-2.3f, 1.2f, 15.7f, 2.9f, 3.1f, 4.6f};
  const double area = std::abs(polygon_area(tri, 3));
  CoverageFilm film(16, 6);
  film.add_polygon(tri, 3, {area, 0, 0}, 0, 6);
  const Image im = film.resolve();
  double worst = 0;
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 16; ++i) worst = std::max(worst, std::abs(im.pixel(i, j)[0] - point_coverage(tri, 3, i, j)));
  CHECK(worst < 2e-3); // the supersampling's own error: an edge crosses at most ~2 · 256 points
  // Drawn band by band (as the rasterizer's threads and sub-bands do), the same bits.
  CoverageFilm banded(16, 6);
  for (int r : {0, 2, 3}) banded.add_polygon(tri, 3, {area, 0, 0}, r, r == 0 ? 2 : r == 2 ? 3 : 6);
  CHECK(banded.resolve().data() == im.data());

  // Vertices 1e12 pixels away (a wild polynomial): rows and columns are clamped before they
  // become integers, and the frame still gets exact coverage.
  const float far[] = {1.0f, 1.0f, 1e12f, 2.0f, 2.0f, 1e12f};
  CoverageFilm wide(16, 6);
  wide.add_polygon(far, 3, {std::abs(polygon_area(far, 3)), 0, 0}, 0, 6);
  const Image wim = wide.resolve();
  CHECK(wim.pixel(0, 0)[0] == Approx(0.0).margin(1e-9));
  CHECK(wim.pixel(5, 4)[0] == Approx(1.0).margin(1e-6));
  CHECK(wim.pixel(15, 5)[0] == Approx(1.0).margin(1e-6));
}

TEST_CASE("Coverage film: steep edges over many rows give exact coverage in any bands", "[raster]") {
  // Quads whose long edges are steeper than 45° (slopes 0, ±0.1 .. ±0.9 pixels per row: rows within
  // one column and across two), one touching the right border and one crossing the left, against
  // supersampled coverage; then drawn in bands of 1 to 7 rows.
  const std::vector<std::vector<float>> quads = {
      {1.3f, 0.4f, 2.9f, 0.4f, 2.9f, 22.7f, 1.3f, 22.7f},      // vertical
      {4.2f, 1.5f, 5.6f, 1.1f, 7.4f, 21.3f, 5.3f, 22.9f},      // slopes 0.09, 0.08
      {10.5f, 2.2f, 11.8f, 2.2f, 9.1f, 20.6f, 7.9f, 21.0f},    // -0.15, -0.2
      {2.1f, 3.3f, 4.0f, 3.0f, 11.9f, 12.1f, 10.2f, 13.0f},    // 0.9
      {10.6f, 5.0f, 11.7f, 5.5f, 11.95f, 23.5f, 10.9f, 23.2f}, // at the right border
      {-3.5f, 6.1f, 0.8f, 6.1f, 1.6f, 19.9f, -2.7f, 19.9f},    // across the left border
  };
  CoverageFilm film(12, 24);
  for (const auto& q : quads) film.add_polygon(q.data(), 4, {std::abs(polygon_area(q.data(), 4)), 0, 0}, 0, 24);
  const Image im = film.resolve();
  double worst = 0;
  for (int j = 0; j < 24; ++j)
    for (int i = 0; i < 12; ++i) {
      double expect = 0;
      for (const auto& q : quads) expect += point_coverage(q.data(), 4, i, j);
      worst = std::max(worst, std::abs(im.pixel(i, j)[0] - expect));
    }
  CHECK(worst < 4e-3); // two overlapping quads' supersampling errors at most
  for (int band = 1; band <= 7; ++band) {
    CoverageFilm banded(12, 24);
    for (int r = 0; r < 24; r += band)
      for (const auto& q : quads)
        banded.add_polygon(q.data(), 4, {std::abs(polygon_area(q.data(), 4)), 0, 0}, r, std::min(24, r + band));
    CHECK(banded.resolve().data() == im.data());
  }
}

TEST_CASE("Coverage film: every pixel gets its exact share of a polygon's area", "[raster]") {
  CoverageFilm film(8, 6);
  // The square [0.5, 2.5] × [0.25, 1.25], value 2 (density 1 per pixel²).
  const float square[] = {0.5f, 0.25f, 2.5f, 0.25f, 2.5f, 1.25f, 0.5f, 1.25f};
  film.add_polygon(square, 4, {2.0, 4.0, 0.0}, 0, 6);
  // The same triangle clockwise (a folded cell): it adds, it does not cancel.
  const float tri[] = {4.0f, 1.0f, 4.0f, 5.0f, 7.0f, 1.0f};
  film.add_polygon(tri, 3, {6.0, 0.0, 0.0}, 0, 6);
  const Image im = film.resolve();
  CHECK(im.pixel(0, 0)[0] == Approx(0.5 * 0.75));
  CHECK(im.pixel(1, 0)[0] == Approx(0.75));
  CHECK(im.pixel(2, 0)[0] == Approx(0.5 * 0.75));
  CHECK(im.pixel(1, 1)[0] == Approx(0.25));
  CHECK(im.pixel(1, 1)[1] == Approx(0.5));
  CHECK(im.pixel(4, 1)[0] == Approx(1.0));   // inside the triangle (density 1)
  CHECK(im.pixel(6, 1)[0] == Approx(0.625)); // left of the hypotenuse x = 7 - 0.75 (y - 1)
  double total = 0, least = 0;
  for (double v : im.data()) total += v, least = std::min(least, v);
  CHECK(total == Approx(2.0 + 4.0 + 6.0));
  CHECK(least > -1e-12);

  // A hexagon partly off the frame keeps exactly its area inside it.
  CoverageFilm big(20, 20);
  std::vector<float> hex;
  for (int k = 0; k < 6; ++k)
    hex.push_back(float(2 + 7 * std::cos(k * std::numbers::pi / 3))),
        hex.push_back(float(10 + 7 * std::sin(k * std::numbers::pi / 3)));
  const double area = polygon_area(hex.data(), 6);
  big.add_polygon(hex.data(), 6, {area, 0, 0}, 0, 20);
  double inside = 0;
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) inside += big.resolve().pixel(i, j)[0];
  // The part with x >= 0 of the hexagon centred at x = 2 (circumradius 7): area minus the
  // cap x < 0, a trapezoid between x = -5 and 0 (half-height 7 sin 60° at x = -1.5 ... cut).
  std::vector<double> cut(hex.begin(), hex.end());
  clip_half_plane(cut, -1.0, 0.0, 0.0); // keep x >= 0
  std::vector<float> cf(cut.begin(), cut.end());
  CHECK(inside == Approx(std::abs(polygon_area(cf.data(), int(cf.size() / 2)))).epsilon(1e-6));
}

TEST_CASE("Raster: the iris clips a cell exactly (one cell, analytic polygon areas)", "[raster]") {
  // Stop = entrance position, T = 0.01: the film flux is T × (the iris's area), whatever the grid.
  LinearPath p = simple_ghost("ghost_1_2");
  SyntheticLens lens({p});
  for (int blades : {0, 5, 6}) {
    for (int grid : {1, 3}) {
      RenderSettings s = raster_settings(grid);
      s.iris = Iris(8.0, blades, 10.0);
      const RenderResult r = FlareRenderer(lens, s).render({0}, white_light());
      const double expected = 0.01 * s.iris.area();
      CHECK(r.paths[0].flux == Approx(expected).epsilon(blades == 0 ? 2e-4 : 1e-5));
      CHECK(luminance_flux(r.image, s.film) == Approx(expected).epsilon(blades == 0 ? 2e-4 : 1e-5));
    }
  }
  // Three stop passes: the second (2.5 ×) limits the entrance radius to 4 mm.
  LinearPath q = simple_ghost("ghost_1_2", 3);
  q.s[0] = 1.0, q.s[1] = 2.5, q.s[2] = 1.25;
  SyntheticLens three({q});
  const RenderResult r = FlareRenderer(three, raster_settings(4)).render({0}, white_light());
  CHECK(r.total_flux() == Approx(0.01 * std::numbers::pi * 16.0).epsilon(2e-4));
}

TEST_CASE("Raster: energy as closed form and as the random renderer", "[raster]") {
  LinearPath p = simple_ghost("ghost_1_2");
  p.s[0] = 2.0;
  p.t1 = 0.004; // T grows to the rim: the flux integrates T over the disc
  p.info.uses_wavelength = true;
  p.chroma = 0.02;
  SyntheticLens lens({p});
  const Light light = white_light(0.05, -0.02);
  const double dz = std::sqrt(1 - 0.05 * 0.05 - 0.02 * 0.02);
  // ∫_{ρ<5} (t0 + t1 ρ²/400) dA = π 25 t0 + t1 2π 5⁴ / (4 · 400).
  const double expected = dz * (0.01 * std::numbers::pi * 25 + 0.004 * 2 * std::numbers::pi * 625 / 1600);
  RenderSettings s = raster_settings(24);
  const RenderResult raster = FlareRenderer(lens, s).render({0}, light);
  s.method = RenderSettings::Method::Random;
  s.samples = 1 << 16;
  const RenderResult random = FlareRenderer(lens, s).render({0}, light);
  CHECK(raster.total_flux() == Approx(expected).epsilon(1e-3));
  CHECK(luminance_flux(raster.image, s.film) == Approx(expected).epsilon(1e-3));
  CHECK(random.total_flux() == Approx(expected).epsilon(5e-3));
  // Same picture in 8 × 8 pixel bins: what differs is the random render's noise and filter
  // blur, and the raster's 8 discrete wavelengths (steps of 10 px in the dispersed rim).
  CHECK(relative_l1(binned(random.image, 8), binned(raster.image, 8)) < 0.05);
}

TEST_CASE("Raster: two renders with different seeds and thread counts are identical", "[raster]") {
  LinearPath p = simple_ghost("ghost_1_2");
  p.s[0] = 2.0;
  p.info.uses_wavelength = true;
  p.chroma = 0.01;
  LinearPath q = simple_ghost("ghost_2_3", 3);
  q.m = 0.9, q.s[1] = 1.5;
  SyntheticLens lens({p, q});
  RenderSettings s = raster_settings(16);
  s.iris = Iris(10.0, 7, 3.0);
  s.seed = 1;
  const RenderResult a = FlareRenderer(lens, s).render({0, 1}, white_light(0.02, 0.01));
  s.seed = 987654321;
  s.threads = 1;
  const RenderResult b = FlareRenderer(lens, s).render({0, 1}, white_light(0.02, 0.01));
  REQUIRE(a.image.data().size() == b.image.data().size());
  CHECK(a.image.data() == b.image.data());
  CHECK(a.total_flux() > 0);
}

TEST_CASE("Raster: folded cells (a caustic inside the grid) keep the energy", "[raster]") {
  FoldedLens lens;
  for (int grid : {7, 64}) {
    RenderSettings s = raster_settings(grid);
    s.iris = Iris(10.0, 6, 0.0);
    const RenderResult r = FlareRenderer(lens, s).render({0}, white_light());
    CHECK(r.total_flux() == Approx(0.01 * s.iris.area()).epsilon(1e-5));
    double least = 0;
    for (double v : r.image.data()) least = std::min(least, v);
    CHECK(least > -1e-9); // mirrored cells add positively
    // Exact tracing of the fold: the illuminance in the column at sensor x is
    // Σ over the preimages |dx/dsensor|; compare the column sums with the random renderer.
    s.method = RenderSettings::Method::Random;
    s.samples = 1 << 18;
    const RenderResult ref = FlareRenderer(lens, s).render({0}, white_light());
    CHECK(luminance_flux(r.image, s.film) == Approx(luminance_flux(ref.image, s.film)).epsilon(5e-3));
  }
}

TEST_CASE("Raster: tessar ghost flux against exact tracing", "[raster][polyflare]") {
  // ghost 2-5 is within 1 % of exact at degree 5 (polyflare_test): the raster keeps that.
  using namespace polyc::flare::tool;
  FlareLensOptions o;
  o.degree = 5;
  o.ghost_list = {{2, 5}};
  auto poly = load_flare_lens(std::string(POLYC_SOURCE_DIR) + "/lenses/brendel-tessar.lens", o);
  o.backend = Backend::reference;
  auto exact = load_flare_lens(std::string(POLYC_SOURCE_DIR) + "/lenses/brendel-tessar.lens", o);
  RenderSettings s = raster_settings(48);
  s.film.width = 180, s.film.height = 120, s.film.sensor_width_mm = poly->lens().sensor.width;
  s.iris = poly->iris();
  Light l;
  l.dx = 0.05, l.dy = 0.03;
  const RenderResult a = FlareRenderer(*poly->evaluator, s).render({0}, l);
  const RenderResult b = FlareRenderer(*exact->evaluator, s).render({0}, l);
  CHECK(a.total_flux() == Approx(b.total_flux()).epsilon(0.01));
  CHECK(relative_l1(a.image, b.image) < 0.05);
}

TEST_CASE("Raster: a multi-coated tessar ghost against exact tracing (--coating multi)", "[raster][polyflare]") {
  // The same ghost with every air-glass surface coated: the stack enters T identically in the
  // polynomial and the exact tracer, and the ghost is far dimmer than uncoated. At one
  // wavelength away from the design's reflectance zero: near it, and over the band with λ a
  // variable, degree 5 does not follow the stack's T (docs/flare.md, "Coatings").
  using namespace polyc::flare::tool;
  FlareLensOptions o;
  o.degree = 5;
  o.ghost_list = {{2, 5}};
  o.vary_wavelength = false;
  o.lambda_nm = 650;
  const std::string path = std::string(POLYC_SOURCE_DIR) + "/lenses/brendel-tessar.lens";
  o.backend = Backend::reference;
  auto bare = load_flare_lens(path, o);
  o.coat_all = polyc::multi_layer_coating(550);
  auto exact = load_flare_lens(path, o);
  o.backend = Backend::jit;
  auto poly = load_flare_lens(path, o);
  RenderSettings s = raster_settings(32);
  s.film.width = 180, s.film.height = 120, s.film.sensor_width_mm = poly->lens().sensor.width;
  s.iris = poly->iris();
  Light l;
  l.dx = 0.05, l.dy = 0.03;
  const RenderResult a = FlareRenderer(*poly->evaluator, s).render({0}, l);
  const RenderResult b = FlareRenderer(*exact->evaluator, s).render({0}, l);
  const RenderResult u = FlareRenderer(*bare->evaluator, s).render({0}, l);
  INFO("ghost flux: multi-coated " << b.total_flux() << ", uncoated " << u.total_flux());
  CHECK(a.total_flux() == Approx(b.total_flux()).epsilon(0.01));
  CHECK(relative_l1(a.image, b.image) < 0.05);
  CHECK(b.total_flux() < 0.15 * u.total_flux()); // 0.094 at 650 nm (exact tracing, both)
}

TEST_CASE("Raster: multi-coated ghosts over the band, reflectances from the coatings at render time",
          "[raster][polyflare]") {
  // λ a variable over 380..780 nm, or fixed at the design's reflectance zero (550 nm): the
  // polynomial T of a multi-coated ghost (two small reflectances with zeros in λ) is 12 % and
  // 11 % off at degree 5; with the reflectances evaluated from
  // the stacks at the cosines of incidence the polynomial gives, the ghost is as accurate as an
  // uncoated or single-coated one (1 % flux, 5 % relative L1, as above).
  using namespace polyc::flare::tool;
  const std::string path = std::string(POLYC_SOURCE_DIR) + "/lenses/brendel-tessar.lens";
  RenderSettings s = raster_settings(32);
  Light l;
  l.dx = 0.05, l.dy = 0.03;
  struct Case {
    polyc::Coating coating;
    double nm; // 0: λ over the band
  };
  const std::pair<int, int> ghost{2, 5};
  for (const Case& c : {Case{polyc::multi_layer_coating(550), 0}, Case{polyc::multi_layer_coating(550), 550},
                        Case{polyc::quarter_wave_coating(550), 0}}) {
    FlareLensOptions o;
    o.degree = 5;
    o.ghost_list = {ghost};
    o.coat_all = c.coating;
    if (c.nm > 0) o.vary_wavelength = false, o.lambda_nm = c.nm;
    o.backend = Backend::reference;
    auto exact = load_flare_lens(path, o);
    o.backend = Backend::jit;
    o.reflectance = FlareLensOptions::Reflectance::render;
    auto split = load_flare_lens(path, o);
    REQUIRE(split->render_reflectance);
    o.reflectance = FlareLensOptions::Reflectance::polynomial;
    auto poly = load_flare_lens(path, o);
    s.film.width = 180, s.film.height = 120, s.film.sensor_width_mm = exact->lens().sensor.width;
    s.iris = exact->iris();
    const RenderResult a = FlareRenderer(*split->evaluator, s).render({0}, l);
    const RenderResult b = FlareRenderer(*exact->evaluator, s).render({0}, l);
    const RenderResult p = FlareRenderer(*poly->evaluator, s).render({0}, l);
    INFO(c.coating.layers.size() << " layers at " << (c.nm > 0 ? std::to_string(c.nm) + " nm" : "380..780 nm")
                                 << ": flux render-time " << a.total_flux() << ", polynomial T " << p.total_flux()
                                 << ", exact " << b.total_flux());
    CHECK(a.total_flux() == Approx(b.total_flux()).epsilon(0.01));
    CHECK(relative_l1(a.image, b.image) < 0.05);
    // What it fixes: the polynomial T of the multi-coated ghost is far further off.
    if (c.coating.layers.size() > 1) CHECK(std::abs(p.total_flux() / b.total_flux() - 1) > 0.03);
  }
}

TEST_CASE("Render-time reflectances: the renderer refuses a path whose T lacks them", "[raster][polyflare]") {
  // The split module alone (T_refract, cos_r1, cos_r2) must not be rendered as if T were whole.
  PathBinding b = PathBinding::bind("ghost_2_5", {{"x"}, {"y"}, {"dx"}, {"dy"}},
                                    {"x", "y", "stop1_x", "stop1_y", "T_refract", "cos_r1", "cos_r2"});
  CHECK(b.info.split_reflectance);
  CHECK_THROWS_WITH(PathBinding::bind("ghost_2_5", {{"x"}, {"y"}, {"dx"}, {"dy"}}, {"x", "y", "T_refract", "cos_r1"}),
                    Catch::Contains("T_refract needs cos_r1 and cos_r2"));
  class Split : public PathEvaluator {
  public:
    Split() { info_.name = "ghost_1_2", info_.split_reflectance = true; }
    std::size_t path_count() const override { return 1; }
    const PathInfo& path(std::size_t) const override { return info_; }
    EntranceDisc entrance(std::size_t) const override { return {0, 0, 5}; }
    std::string describe() const override { return "split"; }
    void evaluate(std::size_t, const RayBatch&, const PathOutputs&) const override {}

  private:
    PathInfo info_;
  } lens;
  CHECK_THROWS_WITH(FlareRenderer(lens, raster_settings()).render({0}, white_light()),
                    Catch::Contains("leaves out the reflectances"));
}

TEST_CASE("Raster: the coarse film keeps the energy and the picture at its scale", "[raster]") {
  // A large ghost on a coarse grid (cells ~20 px on the film): drawn into the 2× and 4× films
  // it keeps its flux and, in 8 px bins, its image.
  LinearPath p = simple_ghost("ghost_1_2");
  p.m = -2.0, p.f = 40.0;
  p.t1 = 0.004;
  p.info.uses_wavelength = true;
  p.chroma = 0.01;
  SyntheticLens lens({p});
  RenderSettings s = raster_settings(16);
  s.iris = Iris(10.0, 6, 0.0);
  const Light light = white_light(0.05, -0.02);
  const RenderResult fine = FlareRenderer(lens, s).render({0}, light);
  for (double px : {16.0, 8.0}) { // cells ~20 px a side: level 1, then level 2
    s.raster_coarse_px = px;
    const RenderResult coarse = FlareRenderer(lens, s).render({0}, light);
    INFO("--coarse-film " << px);
    CHECK(luminance_flux(coarse.image, s.film) == Approx(luminance_flux(fine.image, s.film)).epsilon(1e-6));
    CHECK(relative_l1(binned(coarse.image, 8), binned(fine.image, 8)) < 0.03);
    CHECK(relative_l1(coarse.image, fine.image) > 1e-3); // it did draw coarser
  }
  // The peak gate: only items whose brightest pixel stays below raster_coarse_peak × the light's
  // illuminance go coarse. Above this ghost's peak, the coarse image; below it, the fine one.
  s.raster_coarse_px = 8;
  const RenderResult all = FlareRenderer(lens, s).render({0}, light);
  s.raster_coarse_peak = 1e-12; // brighter than that: stays fine
  CHECK(FlareRenderer(lens, s).render({0}, light).image.data() == fine.image.data());
  s.raster_coarse_peak = 1e300;
  CHECK(FlareRenderer(lens, s).render({0}, light).image.data() == all.image.data());
  CHECK(relative_l1(all.image, fine.image) > 1e-3);
}

TEST_CASE("Raster: cells far outside the iris (clipped by the few planes they can cross) keep exact areas",
          "[raster]") {
  // The stop pass at 3 × (x, y) + 40 × (dx, dy): the 20 mm entrance disc spans 60 mm at the stop,
  // off-centre, so most cell vertices lie far outside the iris in every direction and the cells
  // that cross its rim are clipped by the planes near their vertices' angles only. The flux is
  // T × (the iris's area) / 9, at any grid.
  LinearPath p = simple_ghost("ghost_1_2");
  p.s[0] = 3.0, p.g[0] = 40.0;
  SyntheticLens lens({p});
  for (int blades : {0, 7}) {
    for (int grid : {1, 2, 5, 17}) {
      RenderSettings s = raster_settings(grid);
      s.iris = Iris(8.0, blades, 20.0);
      INFO("blades " << blades << ", grid " << grid);
      const RenderResult r = FlareRenderer(lens, s).render({0}, white_light(0.05, -0.03));
      const double dz = std::sqrt(1 - 0.05 * 0.05 - 0.03 * 0.03);
      const double expected = dz * 0.01 * s.iris.area() / 9;
      CHECK(r.paths[0].flux == Approx(expected).epsilon(blades == 0 ? 2e-4 : 1e-5));
      CHECK(luminance_flux(r.image, s.film) == Approx(expected).epsilon(blades == 0 ? 2e-4 : 1e-5));
    }
  }
}

TEST_CASE("Raster: --cull leaves out the invisible ghost only, and keeps its flux in the statistics", "[raster]") {
  LinearPath bright = simple_ghost("ghost_1_2");
  LinearPath dim = simple_ghost("ghost_2_3");
  dim.t0 = 1e-9, dim.m = 0.7; // its pixels: ~1e-8 of the light's illuminance
  SyntheticLens lens({bright, dim});
  RenderSettings s = raster_settings(16);
  const RenderResult all = FlareRenderer(lens, s).render({0, 1}, white_light());
  const RenderResult alone = FlareRenderer(lens, s).render({0}, white_light());
  s.raster_cull = 1e-6;
  const RenderResult culled = FlareRenderer(lens, s).render({0, 1}, white_light());
  CHECK(culled.image.data() == alone.image.data());
  CHECK(all.image.data() != alone.image.data());
  CHECK(culled.paths[1].culled == 1);
  CHECK(culled.paths[0].culled == 0);
  CHECK(culled.paths[1].flux == Approx(all.paths[1].flux).epsilon(1e-12));
  CHECK(culled.paths[1].flux == Approx(1e-9 * std::numbers::pi * 100).epsilon(2e-4)); // T × the 10 mm iris
  // A threshold above the bright ghost's pixels leaves out both.
  s.raster_cull = 0.5; // its pixels: 0.01 / 0.5² = 0.04 of the light
  const RenderResult none = FlareRenderer(lens, s).render({0, 1}, white_light());
  CHECK(none.image.sum()[1] == 0.0);
}

TEST_CASE("Coverage film: a grid drawn by its shared edges is its cells drawn as polygons", "[raster]") {
  // A warped 6 × 4 grid of quads with different densities and two holes (density 0), and a
  // regular grid of one density: drawn edge by edge (each edge once, with the difference of the
  // densities on its two sides) and cell by cell.
  const int cx = 6, cy = 4;
  auto vertex = [&](int i, int j, bool warp) {
    const double x = 1.3 + 2.1 * i, y = 0.7 + 1.9 * j;
    if (!warp) return std::array<float, 2>{float(x), float(y)};
    return std::array<float, 2>{float(x + 0.4 * std::sin(1.7 * i + 0.9 * j)), float(y + 0.3 * std::cos(1.1 * i - j))};
  };
  for (bool warp : {true, false}) {
    std::vector<double> density(cx * cy);
    for (int k = 0; k < cx * cy; ++k) density[std::size_t(k)] = warp ? 1.0 + 0.37 * (k % 5) : 2.5;
    if (warp) density[7] = density[16] = 0.0;
    CoverageFilm cells(16, 10), edges(16, 10);
    double total = 0;
    std::vector<double> rho(cx * cy, 0.0); // boundary density: density × sign of the area
    for (int j = 0; j < cy; ++j)
      for (int i = 0; i < cx; ++i) {
        const auto a = vertex(i, j, warp), b = vertex(i + 1, j, warp), c = vertex(i + 1, j + 1, warp),
                   d = vertex(i, j + 1, warp);
        const float xy[8] = {a[0], a[1], b[0], b[1], c[0], c[1], d[0], d[1]};
        const double area = polygon_area(xy, 4), value = density[std::size_t(j * cx + i)] * std::abs(area);
        if (value == 0) continue;
        cells.add_polygon(xy, 4, {value, 2 * value, 0}, 0, 10);
        rho[std::size_t(j * cx + i)] = value / area;
        total += value;
      }
    auto r = [&](int i, int j) { return i < 0 || j < 0 || i >= cx || j >= cy ? 0.0 : rho[std::size_t(j * cx + i)]; };
    auto edge = [&](std::array<float, 2> p, std::array<float, 2> q, double d) {
      edges.add_boundary(p[0], p[1], q[0], q[1], {d, 2 * d, 0}, 0, 10);
    };
    for (int j = 0; j <= cy; ++j)
      for (int i = 0; i < cx; ++i) edge(vertex(i, j, warp), vertex(i + 1, j, warp), r(i, j) - r(i, j - 1));
    for (int j = 0; j < cy; ++j)
      for (int i = 0; i <= cx; ++i) edge(vertex(i, j, warp), vertex(i, j + 1, warp), r(i - 1, j) - r(i, j));
    const Image a = cells.resolve(), b = edges.resolve();
    double sum = 0, worst = 0;
    for (std::size_t k = 0; k < a.data().size(); ++k)
      sum += b.data()[k] * (k % 3 == 0), worst = std::max(worst, std::abs(a.data()[k] - b.data()[k]));
    CHECK(sum == Approx(total).epsilon(1e-12));
    CHECK(worst < 1e-12);
    if (!warp) {
      // One density over the rectangle [1.3, 13.9] × [0.7, 8.3]: only its outline is left, and each
      // pixel holds 2.5 × its overlap with the rectangle.
      auto overlap = [](double lo, double hi, int p) {
        return std::max(0.0, std::min(hi, p + 1.0) - std::max(lo, 1.0 * p));
      };
      for (int j = 0; j < 10; ++j)
        for (int i = 0; i < 16; ++i)
          CHECK(b.pixel(i, j)[0] == Approx(2.5 * overlap(1.3, 13.9, i) * overlap(0.7, 8.3, j)).margin(1e-6));
    }
  }
}

TEST_CASE("Raster: shared edges draw the image of one polygon per cell, within rounding", "[raster]") {
  // Wavelengths, an iris that clips, three stop passes, a fold with refinement, and the coarse
  // film: the shared-edge drawing against every cell as its own polygon.
  LinearPath p = simple_ghost("ghost_1_2");
  p.s[0] = 2.0, p.m = -1.3, p.f = 25.0;
  p.t1 = 0.004;
  p.info.uses_wavelength = true;
  p.chroma = 0.02;
  LinearPath q = simple_ghost("ghost_2_3", 3);
  q.m = 0.9, q.s[1] = 1.5;
  SyntheticLens lens({p, q});
  FoldedLens folded;
  for (double coarse_px : {0.0, 1.0}) {
    for (int which : {0, 1}) {
      RenderSettings s = raster_settings(40);
      s.iris = Iris(10.0, 7, 3.0);
      s.raster_coarse_px = coarse_px;
      s.raster_refine_px = 4; // refine the fold's cells (and the large ones)
      const PathEvaluator& ev = which == 0 ? static_cast<const PathEvaluator&>(lens) : folded;
      const std::vector<std::size_t> paths = which == 0 ? std::vector<std::size_t>{0, 1} : std::vector<std::size_t>{0};
      s.raster_shared_edges = false;
      const RenderResult old_way = FlareRenderer(ev, s).render(paths, white_light(0.03, -0.02));
      s.raster_shared_edges = true;
      const RenderResult shared = FlareRenderer(ev, s).render(paths, white_light(0.03, -0.02));
      INFO("coarse film " << coarse_px << ", lens " << which);
      const double flux = luminance_flux(old_way.image, s.film);
      REQUIRE(flux > 0);
      CHECK(luminance_flux(shared.image, s.film) == Approx(flux).epsilon(1e-9));
      CHECK(shared.total_flux() == Approx(old_way.total_flux()).epsilon(1e-12));
      double peak = 0, worst = 0;
      for (std::size_t k = 0; k < old_way.image.data().size(); ++k)
        peak = std::max(peak, old_way.image.data()[k]),
        worst = std::max(worst, std::abs(old_way.image.data()[k] - shared.image.data()[k]));
      // Full resolution: the same coverage summed in another order. The coarse film draws a quad
      // that falls inside one coarse pixel exactly rather than as a point: the same in 8 px bins.
      if (coarse_px == 0) CHECK(worst < 1e-9 * peak);
      else CHECK(relative_l1(binned(shared.image, 8), binned(old_way.image, 8)) < 1e-6);
      CHECK(relative_l1(shared.image, old_way.image) < (coarse_px == 0 ? 1e-9 : 2e-2));
      if (coarse_px > 0) { // it did draw into the coarse films
        s.raster_coarse_px = 0;
        CHECK(relative_l1(FlareRenderer(ev, s).render(paths, white_light(0.03, -0.02)).image, shared.image) > 1e-3);
      }
    }
  }
}

TEST_CASE("Raster: cells far off the frame are not refined, and the image is that of refining them", "[raster]") {
  // The same grid (one sampling rectangle, the whole disc) drawn on the frame and on a frame three
  // times as large around it, where every cell is near the frame and refined: the middle of the
  // large image is the small one, with fewer evaluations.
  HugeCurvedGhost lens;
  PathStats st;
  st.path = 0, st.name = "ghost_1_2";
  st.rect_x0 = st.rect_y0 = -12, st.rect_x1 = st.rect_y1 = 12;
  st.pilot_flux = 1;
  RenderSettings s = raster_settings(16);
  s.iris = Iris(10.0, 6, 0.0);
  s.raster_refine_px = 64; // every cell (~ 40 px a side) is refined
  WorkerPool pool(2);
  const RenderResult small = render_raster(lens, s, pool, {st}, white_light());
  RenderSettings big = s;
  big.film.width = 3 * s.film.width, big.film.height = 3 * s.film.height;
  big.film.sensor_width_mm = 3 * s.film.sensor_width_mm;
  const RenderResult large = render_raster(lens, big, pool, {st}, white_light());
  CHECK(small.rays < large.rays / 2);
  Image middle(s.film.width, s.film.height);
  for (int j = 0; j < s.film.height; ++j)
    for (int i = 0; i < s.film.width; ++i)
      for (int c = 0; c < 3; ++c) middle.pixel(i, j)[c] = large.image.pixel(i + s.film.width, j + s.film.height)[c];
  const double flux = luminance_flux(small.image, s.film);
  REQUIRE(flux > 0);
  CHECK(luminance_flux(middle, s.film) == Approx(flux).epsilon(1e-5));
  CHECK(relative_l1(middle, small.image) < 2e-5); // float film positions, offset by the frame
  // And refinement matters here: without it the image is another.
  s.raster_max_refine = 1;
  CHECK(relative_l1(render_raster(lens, s, pool, {st}, white_light()).image, small.image) > 1e-3);
}
