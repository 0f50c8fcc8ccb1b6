// Validity clipping (polyflare --clip-surfaces): on the Canon anamorphic a degree-3 ghost carries
// light along rays the exact tracer loses (surfaces missed, total internal reflection); with the
// domain, order and radicand outputs at the lossy surfaces clipped in the rasterizer like the
// iris, its energy comes close to exact tracing's.
#include "compiler/paths/expand.h"
#include "runtime/flare/renderer.h"
#include "tools/polyflare/flare_lens.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

using namespace polyc::flare;
using namespace polyc::flare::tool;

namespace {

const std::string kAnamorphic = std::string(POLYC_SOURCE_DIR) + "/lenses/canon-anamorphic-42.lens";

double raster_flux(const FlareLens& lens, const Light& light) {
  RenderSettings s;
  s.film.width = 120, s.film.height = 120;
  s.film.sensor_width_mm = lens.lens().sensor.width;
  s.iris = lens.iris();
  s.method = RenderSettings::Method::Raster;
  s.raster_grid = 48;
  s.raster_wavelengths = 2;
  return FlareRenderer(*lens.evaluator, s).render({0}, light).total_flux();
}

// sensor = −0.5 (x, y), the stop pass at (x, y), and (with `margin`) one validity margin x − 3:
// the rays with x < 3 are lost. Linear, so clipping at its zero crossing is exact.
class HalfLostLens : public PathEvaluator {
public:
  explicit HalfLostLens(bool margin) {
    info_.name = "ghost_1_2";
    info_.stop_passes = 1;
    info_.margins = margin ? 1 : 0;
  }
  std::size_t path_count() const override { return 1; }
  const PathInfo& path(std::size_t) const override { return info_; }
  EntranceDisc entrance(std::size_t) const override { return {0, 0, 20}; }
  std::string describe() const override { return "half lost"; }
  void evaluate(std::size_t, const RayBatch& r, const PathOutputs& o) const override {
    for (std::size_t k = 0; k < r.count; ++k) {
      o.sensor_x[k] = -0.5f * r.x[k], o.sensor_y[k] = -0.5f * r.y[k];
      o.stop_x[0][k] = r.x[k], o.stop_y[0][k] = r.y[k];
      o.transmittance[k] = 0.01f;
      o.valid[k] = 1;
      if (info_.margins && o.margin[0]) o.margin[0][k] = r.x[k] - 3.0f;
    }
  }

private:
  PathInfo info_;
};

} // namespace

TEST_CASE("Raster: a linear validity margin cuts the iris disc at its zero crossing exactly", "[raster][validity]") {
  RenderSettings s;
  s.film.width = 240, s.film.height = 240, s.film.sensor_width_mm = 24.0;
  s.iris = Iris(10.0);
  s.method = RenderSettings::Method::Raster;
  s.raster_grid = 29; // cell edges nowhere near x = 3
  Light light;
  const double whole = FlareRenderer(HalfLostLens(false), s).render({0}, light).total_flux();
  const double cut = FlareRenderer(HalfLostLens(true), s).render({0}, light).total_flux();
  // The part of the radius-10 disc with x >= 3.
  const double share = (100 * std::acos(0.3) - 3 * std::sqrt(91.0)) / (100 * std::numbers::pi);
  REQUIRE(whole > 0);
  CHECK(cut / whole == Approx(share).epsilon(2e-3));
}

TEST_CASE("Anamorphic: validity clipping brings a phantom-lit ghost's energy to exact tracing's",
          "[polyflare][validity]") {
  Light light;
  light.dx = 0.05, light.dy = 0.03;
  FlareLensOptions o;
  o.degree = 3;
  o.ghost_list = {{3, 5}};
  o.light = light;
  o.clip = FlareLensOptions::Clip::none; // the default is auto
  const auto plain = load_flare_lens(kAnamorphic, o);
  o.clip = FlareLensOptions::Clip::automatic;
  const auto clipped = load_flare_lens(kAnamorphic, o);
  CHECK(!clipped->clip_report.empty());
  CHECK(clipped->evaluator->path(0).margins > 0);
  o.clip = FlareLensOptions::Clip::none;
  o.backend = Backend::reference;
  const auto exact = load_flare_lens(kAnamorphic, o);
  const double p = raster_flux(*plain, light), c = raster_flux(*clipped, light), e = raster_flux(*exact, light);
  INFO("flux: plain " << p << ", clipped " << c << ", exact " << e);
  REQUIRE(e > 0);
  // Measured (48² grid, 2 wavelengths): 2.60× exact without clipping, 1.09× with it (its own five
  // surfaces, margins at degree 5; 1.10× at degree 3).
  CHECK(p / e > 2.0);
  CHECK(std::abs(c / e - 1) < 0.2);
}

namespace {

// A ghost's first exact losses per surface on the chooser's grid (24² over its entrance disc, the
// rays its polynomial lands through the iris circle at one of 3 wavelengths, each traced at the
// first of them), counted here apart from clip_surfaces.cpp: the surface of optics' first fatal
// status.
std::map<int, int> first_losses(const FlareLens& f, std::size_t path, const Light& light, int& traced) {
  polyc::paths::ExpansionSetup s = f.compilation.setup;
  const polyc::poly::PolySystem& sys = f.compilation.systems[path];
  const polyc::paths::VariableLayout& L = s.layout;
  const double r = f.iris().radius(), film = 0.525 * std::max(f.lens().sensor.width, f.lens().sensor.height);
  std::vector<double> in(s.inputs.size()), out(sys.outputs.size());
  for (std::size_t v = 0; v < in.size(); ++v) in[v] = s.inputs[v].offset;
  std::map<int, int> lost;
  traced = 0;
  for (int j = 0; j < 24; ++j)
    for (int i = 0; i < 24; ++i) {
      const double u = (i + 0.5) / 12 - 1, w = (j + 0.5) / 12 - 1;
      if (u * u + w * w > 1) continue;
      in[std::size_t(L.x)] = s.inputs[std::size_t(L.x)].offset + s.inputs[std::size_t(L.x)].scale * u;
      in[std::size_t(L.y)] = s.inputs[std::size_t(L.y)].offset + s.inputs[std::size_t(L.y)].scale * w;
      const Light::EntranceRay ray = light.ray_at(in[std::size_t(L.x)], in[std::size_t(L.y)]);
      in[std::size_t(L.dx)] = ray.dx, in[std::size_t(L.dy)] = ray.dy;
      bool landed = false;
      for (int l = 0; l < 3 && !landed; ++l) {
        const polyc::poly::Variable& vl = s.inputs[std::size_t(L.lambda)];
        in[std::size_t(L.lambda)] = vl.offset + vl.scale * ((l + 0.5) / 1.5 - 1);
        polyc::poly::evaluate(sys, in.data(), out.data());
        landed = std::abs(out[0]) <= film && std::abs(out[1]) <= film;
        for (std::size_t k = 0; k < sys.outputs.size(); ++k)
          if (sys.outputs[k].name.rfind("stop", 0) == 0 && sys.outputs[k].name.back() == 'x')
            landed = landed && out[k] * out[k] + out[k + 1] * out[k + 1] <= r * r;
      }
      if (!landed) continue;
      ++traced;
      const polyc::paths::ExactOutputs e = polyc::paths::exact_outputs(f.compilation.paths[path], s, in.data());
      if (!e.status.ok() && e.status.fatal.surface != f.lens().stop_index) ++lost[e.status.fatal.surface];
    }
  return lost;
}

int surface_of_output(const std::string& n) { return std::stoi(n.substr(n.find_first_of("0123456789"))) - 1; }
bool is_validity(const std::string& n) {
  return n.rfind("domain", 0) == 0 || n.rfind("order", 0) == 0 || n.rfind("radicand", 0) == 0 ||
         n.rfind("aperture", 0) == 0;
}

} // namespace

TEST_CASE("Anamorphic: --clip-surfaces auto clips each ghost where its own exact rays are lost",
          "[polyflare][validity]") {
  Light light;
  light.dx = 0.05, light.dy = 0.03;
  FlareLensOptions o;
  o.degree = 3;
  o.ghost_list = {{3, 5}, {27, 28}};
  o.light = light;
  o.clip = FlareLensOptions::Clip::automatic;
  o.clip_prune = false;     // every chosen surface's outputs, to check them
  o.clip_phantom_share = 0; // and every ghost with phantom light clipped
  const auto f = load_flare_lens(kAnamorphic, o);
  const ClipSurfaceChoice& c = f->clip_choice;
  REQUIRE(c.paths.size() == 2);
  std::vector<std::vector<int>> chosen;
  for (std::size_t k = 0; k < 2; ++k) {
    const PathClip& p = c.paths[k];
    REQUIRE(p.name == f->compilation.paths[k].path.name);
    int traced = 0;
    const std::map<int, int> lost = first_losses(*f, k, light, traced);
    CHECK(p.traced == traced);
    // Every surface where the ghost loses rays (clip_min_share 0: one ray) is chosen, lossiest
    // first, unless it would take the ghost past clip_max_outputs (96) validity outputs; no other
    // surface is.
    std::vector<std::pair<int, int>> by(lost.size()); // (-lost, surface)
    std::transform(lost.begin(), lost.end(), by.begin(), [](const auto& q) { return std::pair{-q.second, q.first}; });
    std::sort(by.begin(), by.end());
    std::vector<int> expected;
    int outputs = 0;
    for (const auto& [minus, surface] : by) {
      if (-minus < o.clip_min_share * traced) break;
      const int n = validity_outputs(f->compilation.paths[k], surface, false);
      if (outputs + n > o.clip_max_outputs) continue;
      outputs += n, expected.push_back(surface);
    }
    std::string list;
    for (int q : p.surfaces) list += " " + std::to_string(q + 1);
    INFO(p.name << ": surfaces" << list << "; " << c.describe());
    CHECK(p.surfaces == expected);
    CHECK(p.outputs == outputs);
    // The compiled ghost carries validity outputs at exactly those surfaces.
    std::vector<int> at;
    for (const auto& out : f->compilation.systems[k].outputs)
      if (is_validity(out.name)) at.push_back(surface_of_output(out.name));
    for (int s : at) CHECK(std::find(expected.begin(), expected.end(), s) != expected.end());
    for (int s : expected) CHECK(std::find(at.begin(), at.end(), s) != at.end());
    CHECK(int(at.size()) <= outputs);
    CHECK(f->evaluator->path(k).margins == int(at.size()));
    chosen.push_back(expected);
  }
  // Measured: ghost 3-5 at surfaces 11 14 40, ghost 27-28 at 11 14 40 33 35 32 13 (1-based).
  // Over every ray of the disc (not only those the polynomial lands) they were 11 3 14 7 9 40 and
  // 11 7 14 3 9 40 32 33 35: surfaces 3, 7 and 9 lose only rays the polynomial sends off the film
  // or outside the iris, whose margins pruning dropped anyway.
  CHECK(chosen[0] == std::vector<int>{10, 13, 39});
  CHECK(chosen[1] == std::vector<int>{10, 13, 39, 32, 34, 31, 12});
}

TEST_CASE("Anamorphic: pruned validity outputs keep a phantom-lit ghost near exact tracing's energy",
          "[polyflare][validity]") {
  Light light;
  light.dx = 0.05, light.dy = 0.03;
  FlareLensOptions o;
  o.degree = 3;
  o.ghost_list = {{27, 28}};
  o.light = light;
  o.clip = FlareLensOptions::Clip::none; // the default is auto
  const auto plain = load_flare_lens(kAnamorphic, o);
  o.clip = FlareLensOptions::Clip::automatic;
  const auto pruned = load_flare_lens(kAnamorphic, o);
  o.clip_prune = false;
  const auto full = load_flare_lens(kAnamorphic, o);
  o.clip_prune = true, o.clip_degree = 3; // the margins at the ghost's degree: their truncation
  const auto three = load_flare_lens(kAnamorphic, o);
  o.clip_degree = 5, o.degree = 5; // everything at degree 5
  const auto five = load_flare_lens(kAnamorphic, o);
  o.degree = 3;
  o.clip = FlareLensOptions::Clip::none;
  o.backend = Backend::reference;
  const auto exact = load_flare_lens(kAnamorphic, o);
  const double p = raster_flux(*plain, light), c = raster_flux(*pruned, light), u = raster_flux(*full, light),
               m3 = raster_flux(*three, light), d5 = raster_flux(*five, light), e = raster_flux(*exact, light);
  INFO("flux: plain " << p << ", pruned " << c << " (" << pruned->evaluator->path(0).margins << " margins), unpruned "
                      << u << " (" << full->evaluator->path(0).margins << "), margins at degree 3 " << m3
                      << ", all at degree 5 " << d5 << ", exact " << e);
  REQUIRE(e > 0);
  // Measured (48² grid, 2 wavelengths): 10.2× exact without clipping; clipped at its seven
  // surfaces with the margins at degree 5 (the rest at 3) 1.27×, with the 20 validity outputs or
  // the 2 of them that cut its grid rays alike; the margins at degree 3: 2.08×; all at degree 5:
  // 1.24×.
  CHECK(pruned->evaluator->path(0).margins < full->evaluator->path(0).margins);
  CHECK(p / e > 8);
  CHECK(c / e > 1.1);
  CHECK(c / e < 1.4);
  CHECK(std::abs(c / u - 1) < 0.01);
  CHECK(m3 / e > 1.8);
  CHECK(m3 / e < 2.4);
  CHECK(d5 / e < 1.4);
}

TEST_CASE("polyflare clip surfaces: a fit and surfaces out of range are refused", "[polyflare][validity]") {
  FlareLensOptions o;
  o.ghost_list = {{3, 5}};
  o.clip = FlareLensOptions::Clip::list;
  o.clip_list = {99};
  CHECK_THROWS_WITH(load_flare_lens(kAnamorphic, o), Catch::Contains("out of range"));
  o.clip_list = {11};
  o.fit = "lsq";
  CHECK_THROWS_WITH(load_flare_lens(kAnamorphic, o), Catch::Contains("--fit"));
  o.clip = FlareLensOptions::Clip::automatic; // asked for by name: the same error
  CHECK_THROWS_WITH(load_flare_lens(kAnamorphic, o), Catch::Contains("--clip-surfaces needs Taylor systems"));
}

TEST_CASE("polyflare clip surfaces: auto is the default, none for fitted systems with a note",
          "[polyflare][validity]") {
  Light light;
  light.dx = 0.05, light.dy = 0.03;
  FlareLensOptions o;
  CHECK(!o.clip.has_value());
  o.ghost_list = {{3, 5}};
  o.light = light;
  std::vector<std::string> notes;
  o.log = [&](const std::string& s) { notes.push_back(s); };
  const auto clipped = load_flare_lens(kAnamorphic, o);
  CHECK(clipped->clip == FlareLensOptions::Clip::automatic);
  CHECK(clipped->evaluator->path(0).margins > 0); // ghost 3-5 loses most of its landing rays
  notes.clear();
  o.fit = "lsq", o.fit_rays = 400;
  const auto fitted = load_flare_lens(kAnamorphic, o);
  CHECK(fitted->clip == FlareLensOptions::Clip::none);
  CHECK(fitted->evaluator->path(0).margins == 0);
  CHECK(std::count_if(notes.begin(), notes.end(), [](const std::string& s) {
          return s.find("--clip-surfaces none: validity clipping needs Taylor systems") != std::string::npos;
        }) == 1);
  // And it renders.
  CHECK(raster_flux(*fitted, light) > 0);
  o.fit.clear();
  o.backend = Backend::reference; // exact tracing loses its rays itself: nothing to clip
  CHECK(load_flare_lens(kAnamorphic, o)->clip == FlareLensOptions::Clip::none);
}
