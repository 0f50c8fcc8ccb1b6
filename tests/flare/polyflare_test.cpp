// The renderer on a real lens through the real stages (frontend → paths → JIT / exact tracer):
// back ends agree, energy is stable in the sample count, a well-converging ghost matches the
// exact trace, and the tool's selection parsing.
#include "compiler/paths/walk.h"
#include "frontend/coatings.h"
#include "runtime/flare/renderer.h"
#include "tools/polyflare/exact_evaluator.h"
#include "tools/polyflare/flare_lens.h"
#include "tools/polyflare/ghost_check.h"

#include <catch2/catch.hpp>

using namespace polyc::flare;
using namespace polyc::flare::tool;

namespace {

const std::string kTessar = std::string(POLYC_SOURCE_DIR) + "/lenses/brendel-tessar.lens";

RenderSettings small(const FlareLens& lens, std::uint64_t samples) {
  RenderSettings s;
  s.film.width = 180, s.film.height = 120;
  s.film.sensor_width_mm = lens.lens().sensor.width;
  s.iris = lens.iris();
  s.samples = samples;
  s.seed = 3;
  return s;
}

Light light() {
  Light l;
  l.dx = 0.05, l.dy = 0.03;
  return l;
}

std::vector<std::size_t> all_paths(const FlareLens& lens) {
  std::vector<std::size_t> v(lens.evaluator->path_count());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = i;
  return v;
}

} // namespace

TEST_CASE("Tessar: 21 ghosts, the stop's iris, JIT and interpreted renders agree", "[polyflare]") {
  FlareLensOptions o;
  o.ghost_list = {{2, 5}, {6, 7}, {3, 8}};
  auto jit = load_flare_lens(kTessar, o);
  o.backend = Backend::interpreted;
  auto interp = load_flare_lens(kTessar, o);
  REQUIRE(jit->evaluator->path_count() == 3);
  CHECK(jit->evaluator->path(0).name == "ghost_2_5");
  CHECK(jit->evaluator->path(0).stop_passes == 3); // reflects behind and in front of the stop
  CHECK(jit->evaluator->path(1).stop_passes == 1);
  CHECK(jit->iris().radius() == Approx(15.0));
  const RenderResult a = FlareRenderer(*jit->evaluator, small(*jit, 8192)).render(all_paths(*jit), light());
  const RenderResult b = FlareRenderer(*interp->evaluator, small(*interp, 8192)).render(all_paths(*interp), light());
  // float kernels vs double interpretation: a few rays may flip the iris test at its edge
  CHECK(a.total_flux() == Approx(b.total_flux()).epsilon(1e-3));
  CHECK(relative_l1(a.image, b.image) < 0.01);

  FlareLensOptions every;
  CHECK(load_flare_lens(kTessar, every)->evaluator->path_count() == 21);
}

TEST_CASE("Tessar: doubling the samples changes the energy by < 1 %", "[polyflare]") {
  auto lens = load_flare_lens(kTessar, FlareLensOptions{});
  const RenderResult a = FlareRenderer(*lens->evaluator, small(*lens, 8192)).render(all_paths(*lens), light());
  const RenderResult b = FlareRenderer(*lens->evaluator, small(*lens, 16384)).render(all_paths(*lens), light());
  CHECK(b.total_flux() == Approx(a.total_flux()).epsilon(0.01));
}

TEST_CASE("Tessar: a well-converging ghost matches exact tracing", "[polyflare]") {
  // ghost 2-5 converges over the whole pupil (bench_flare_ghosts: 0.1 mm rms at degree 5).
  FlareLensOptions o;
  o.degree = 5;
  o.ghost_list = {{2, 5}};
  auto poly = load_flare_lens(kTessar, o);
  o.backend = Backend::reference;
  auto exact = load_flare_lens(kTessar, o);
  const RenderResult a = FlareRenderer(*poly->evaluator, small(*poly, 16384)).render({0}, light());
  const RenderResult b = FlareRenderer(*exact->evaluator, small(*exact, 16384)).render({0}, light());
  CHECK(a.total_flux() == Approx(b.total_flux()).epsilon(0.01));
  CHECK(relative_l1(a.image, b.image) < 0.1); // per pixel, noise included
}

TEST_CASE("Ghost selections and back ends parse with helpful errors", "[polyflare]") {
  CHECK(parse_ghost_selection("all").all);
  CHECK(parse_ghost_selection("top-7").top == 7);
  const GhostSelection g = parse_ghost_selection("3,7,1,2");
  REQUIRE(g.pairs.size() == 2);
  CHECK(g.pairs[1] == std::pair<int, int>{1, 2});
  CHECK_THROWS_WITH(parse_ghost_selection("3,7,1"), Catch::Contains("pairs"));
  CHECK_THROWS_WITH(parse_ghost_selection("7,3"), Catch::Contains("I < J"));
  CHECK_THROWS_WITH(parse_ghost_selection("top-x"), Catch::Contains("not an integer"));
  CHECK_THROWS_WITH(parse_backend("gpu"), Catch::Contains("expected"));
  FlareLensOptions o;
  o.ghost_list = {{4, 6}}; // surface 4 is the tessar's iris
  CHECK_THROWS_WITH(load_flare_lens(kTessar, o), Catch::Contains("cannot reflect"));
  o.ghost_list = {{2, 40}};
  CHECK_THROWS_WITH(load_flare_lens(kTessar, o), Catch::Contains("surfaces 1..8"));
}

TEST_CASE("Tessar: per-ghost degrees raise the slow ghost and render like exact tracing", "[polyflare]") {
  // Ghost 1-8 (between the outer surfaces) puts ~30 % too much light on the film at degree 3,
  // ~1.5 % at degree 9; ghost 2-5 is right at degree 3 (bench_flare/compare.sh, docs/flare.md).
  FlareLensOptions o;
  o.ghost_list = {{1, 8}, {2, 5}};
  o.light = light();
  o.max_degree = 9;
  o.backend = Backend::interpreted;
  auto chosen = load_flare_lens(kTessar, o);
  REQUIRE(chosen->systems().size() == 2);
  CHECK(chosen->systems()[0].degree >= 7);
  CHECK(chosen->systems()[1].degree == 3);
  CHECK(chosen->max_degree == chosen->systems()[0].degree);
  CHECK_THAT(chosen->degree_report, Catch::Contains("ghost_1_8") && Catch::Contains("d3 +29"));
  o.max_degree = 0;
  auto fixed = load_flare_lens(kTessar, o);
  o.backend = Backend::reference;
  auto exact = load_flare_lens(kTessar, o);
  const auto flux = [&](const FlareLens& l) {
    return FlareRenderer(*l.evaluator, small(l, 16384)).render({0}, light()).paths[0].flux;
  };
  const double e = flux(*exact);
  CHECK(flux(*fixed) / e == Approx(1.29).margin(0.04));
  CHECK(flux(*chosen) / e == Approx(1.0).margin(0.03));
  o.backend = Backend::interpreted;
  o.max_degree = 2;
  CHECK_THROWS_WITH(load_flare_lens(kTessar, o), Catch::Contains("below --degree"));
}

TEST_CASE("Reflections apart: T_refract x R(cos_r1) x R(cos_r2) is the whole T of exact tracing", "[polyflare]") {
  // The paths stage with Scene::out_reflections records each reflection's cosine of incidence
  // instead of multiplying its reflectance in; the render-time product must be the same T.
  using namespace polyc::flare::tool;
  FlareLensOptions o;
  o.ghost_list = {{2, 5}, {1, 8}};
  o.coat_all = polyc::multi_layer_coating(550);
  o.backend = Backend::reference;
  auto lens = load_flare_lens(kTessar, o);
  polyc::paths::ExpansionSetup split = lens->compilation.setup;
  split.reflections = true;
  const std::vector<std::string> names = polyc::paths::output_names(split, 1, 2);
  CHECK(names.back() == "cos_r2");
  const polyc::paths::VariableLayout& l = split.layout;
  for (std::size_t k = 0; k < lens->compilation.paths.size(); ++k) {
    const polyc::paths::LightPath& path = lens->compilation.paths[k];
    for (double x : {-3.0, 0.5, 4.0}) {
      std::vector<double> in(std::size_t(l.count), 0.0);
      in[std::size_t(l.x)] = x, in[std::size_t(l.y)] = -0.4 * x, in[std::size_t(l.dx)] = 0.05;
      in[std::size_t(l.dy)] = 0.03, in[std::size_t(l.lambda)] = 470 + 20 * x;
      const auto whole = polyc::paths::exact_outputs(path, lens->compilation.setup, in.data());
      const auto apart = polyc::paths::exact_outputs(path, split, in.data());
      REQUIRE(whole.status.ok());
      REQUIRE(apart.values.size() == whole.values.size() + 2);
      const std::size_t t = 2 + 2 * std::size_t(path.stop_passes);
      const double cos[2] = {apart.values[t + 1], apart.values[t + 2]};
      double product = apart.values[t];
      int found = 0;
      for (std::size_t e = 0; e < path.path.events.size(); ++e) {
        const polyc::optics::Event& ev = path.path.events[e];
        if (ev.kind != polyc::optics::EventKind::Reflect) continue;
        const double lambda = in[std::size_t(l.lambda)];
        CHECK(cos[found] > 0.5);
        CHECK(cos[found] <= 1.0);
        product *= polyc::paths::reflectance(cos[found++], polyc::optics::index_of(ev.before, lambda),
                                             polyc::optics::index_of(path.beyond[e], lambda),
                                             polyc::paths::coating_of(ev), lambda);
      }
      CHECK(found == 2);
      CHECK(product == Approx(whole.values[t]).epsilon(1e-12));
      CHECK(product < 1e-3); // two multi-coated reflections
    }
  }
}

TEST_CASE("Ghost check: the tessar's slowly converging ghost 1-8 is reported, exact against itself is clean",
          "[polyflare]") {
  FlareLensOptions o;
  o.light = light();
  const auto lens = load_flare_lens(kTessar, o);
  const ExactPathEvaluator exact(lens->compilation.paths, lens->compilation.setup);
  std::vector<std::size_t> ghosts;
  for (std::size_t p : all_paths(*lens))
    if (lens->evaluator->path(p).ghost_i > 0) ghosts.push_back(p);
  REQUIRE(ghosts.size() == 21);
  GhostCheckOptions c;
  c.flux.grid = 16;
  c.flux.light = light();
  c.flux.iris_radius = lens->iris().radius();
  c.flux.film_half_width = 0.5 * lens->lens().sensor.width;
  c.flux.film_half_height = 0.5 * lens->lens().sensor.height;
  const GhostCheckReport r = check_ghosts(*lens->evaluator, exact, ghosts, lens->compilation.setup, c);
  REQUIRE(!r.checked.empty());
  CHECK(r.checked_share >= 0.9);
  CHECK(r.checked.size() < ghosts.size()); // the faint ones are not traced
  // Brightest first; ghost 1-8 at degree 3 is +30 % (docs/flare.md); the others within 10 %.
  for (std::size_t k = 1; k < r.checked.size(); ++k) CHECK(r.checked[k - 1].poly_flux >= r.checked[k].poly_flux);
  int flagged = 0;
  for (const GhostCheck& g : r.checked) {
    INFO(g.name << ": " << g.error());
    if (g.name == "ghost_1_8") CHECK(g.error() == Approx(0.30).margin(0.08));
    else CHECK(std::abs(g.error()) < c.tolerance);
    flagged += g.judged && std::abs(g.error()) > c.tolerance;
  }
  CHECK(flagged == 1);
  CHECK(r.poor(c.tolerance) == 1);
  const std::string text = format_ghost_check(r, c);
  CHECK(text.find("warning: 1 of the") != std::string::npos);
  CHECK(text.find("ghost_1_8    film flux +") != std::string::npos);
  // Exact tracing against itself: nothing lost, nothing off, no warning.
  const GhostCheckReport self = check_ghosts(exact, exact, ghosts, lens->compilation.setup, c);
  CHECK(self.poor(c.tolerance) == 0);
  for (const GhostCheck& g : self.checked) CHECK(g.lost == 0);
  CHECK(format_ghost_check(self, c).empty());
}
