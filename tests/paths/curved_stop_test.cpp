// A curved stop: the polynomial's stop-pass outputs are the ray's hit point on the stop surface,
// as the exact tracer tests it, so polynomial and exact agree on which rays the stop passes except
// within the polynomial's own error of the rim. Tested at the vertex plane instead (the old
// rule), rays well inside the tolerance band disagree.
#include "compiler/optics/transfer.h"
#include "compiler/paths/expand.h"
#include "compiler/paths/light_paths.h"
#include "compiler/poly/poly_system.h"
#include "frontend/load.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <random>

using namespace polyc;

namespace {

struct Agreement {
  int rays = 0, near_rim = 0, far_disagree = 0, plane_far_disagree = 0;
  double worst_stop_error = 0; // |polynomial − exact| of the stop hit within 0.5 mm of the rim, mm
};

// Rays over the path's input domain (positions over 1.25 × the entrance radius, the field box),
// those vignetted by another surface left out. `band` is the tolerance around
// the rim (mm) within which the two may disagree.
Agreement compare_at_stop(const char* text, int degree, double band) {
  const LensFile file = frontend::parse_lens_string(text, "curved-stop.lens");
  const LensSystem& lens = file.lens;
  Scene scene = file.scene;
  scene.degree = degree;
  scene.ghosts = false;
  const paths::ExpansionSetup setup = paths::make_setup(lens, scene, degree);
  const paths::LightPath path = paths::image_path(lens, setup.path_options);
  const poly::PolySystem system = paths::expand_path(path, setup);
  const std::vector<std::string> names = paths::output_names(setup, path.stop_passes);
  std::size_t sx = 0;
  while (names[sx] != "stop1_x") ++sx;
  const double R = lens.surfaces[size_t(lens.stop_index)].semi_aperture;
  std::size_t plane_event = 0; // the flight that arrives at the stop's vertex plane
  while (!(path.path.events[plane_event + 1].surface == lens.stop_index &&
           path.path.events[plane_event + 1].kind == optics::EventKind::Refract))
    ++plane_event;

  Agreement a;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> p(setup.inputs.size()), out(system.outputs.size());
  for (int k = 0; k < 40000; ++k) {
    for (std::size_t v = 0; v < p.size(); ++v)
      p[v] = setup.inputs[v].offset + setup.inputs[v].scale * u(rng) * (v < 2 ? 1.25 : 1.0);
    const paths::ExactOutputs e = paths::exact_outputs(path, setup, p.data());
    if (!e.status.ok()) continue; // missed or TIR: not a vignetting question
    if (!e.status.vignetted.ok() && e.status.vignetted.surface != lens.stop_index) continue; // another rim
    ++a.rays;
    poly::evaluate(system, p.data(), out.data());
    const double r_exact = std::hypot(e.values[sx], e.values[sx + 1]);
    const double r_poly = std::hypot(out[sx], out[sx + 1]);
    if (std::abs(r_exact - R) < 0.5) // the polynomial's error where it decides
      a.worst_stop_error = std::max(a.worst_stop_error,
                                    std::hypot(out[sx] - e.values[sx], out[sx + 1] - e.values[sx + 1]));
    // The exact tracer's status says the same as its stop hit (the only narrow aperture).
    const bool exact_passes = e.status.vignetted.ok();
    REQUIRE(exact_passes == (r_exact <= R));
    const bool poly_passes = r_poly <= R;
    const bool far = std::abs(r_exact - R) > band;
    a.near_rim += far ? 0 : 1;
    if (far && poly_passes != exact_passes) ++a.far_disagree;
    // The old rule: the ray where it crosses the stop's vertex plane.
    optics::Ray<double> ray{p[0], p[1], p[2], p[3], +1};
    double plane_r = 0;
    (void)optics::transfer(path.path, ray, scene.lambda_nm, 0.0,
                           [&](const optics::Event&, std::size_t i, const optics::Ray<double>& r, const auto*) {
      if (i == plane_event) plane_r = std::hypot(r.x, r.y);
    });
    if (far && (plane_r <= R) != exact_passes) ++a.plane_far_disagree;
  }
  return a;
}

} // namespace

TEST_CASE("curved stop: polynomial and exact agree on vignetting away from the rim", "[paths][stop]") {
  SECTION("a curved stop in air (R -20) behind a positive lens") {
    const Agreement a = compare_at_stop(R"(lens "curved stop in air" {
  surface { radius 60   thickness 3  medium index 1.5 semi_aperture 14 }
  surface { radius -200 thickness 10 medium air semi_aperture 14 }
  stop {    radius -20  thickness 30 semi_aperture 6 }
  surface { radius 80   thickness 6  medium index 1.5 semi_aperture 25 }
  surface { flat        thickness 60 medium air semi_aperture 25 }
})",
                                        7, 0.02);
    INFO("rays " << a.rays << ", near the rim " << a.near_rim << ", worst stop error " << a.worst_stop_error
                 << " mm, vertex-plane rule disagreements " << a.plane_far_disagree);
    CHECK(a.rays > 20000);
    CHECK(a.near_rim > 20);
    CHECK(a.worst_stop_error < 0.02); // the band is wider than the polynomial's error at the stop
    CHECK(a.far_disagree == 0);
    CHECK(a.plane_far_disagree > 100); // testing at the vertex plane is visibly wrong
  }
  SECTION("a stop that is a glass surface (R 25, air to glass)") {
    const Agreement a = compare_at_stop(R"(lens "curved glass stop" {
  sensor 12 x 8
  surface { radius 50   thickness 3  medium index 1.5 semi_aperture 14 }
  surface { radius -300 thickness 8  medium air semi_aperture 14 }
  stop {    radius 25   thickness 8  medium index 1.6 semi_aperture 7 }
  surface { radius -60  thickness 40 medium air semi_aperture 16 }
})",
                                        7, 0.02);
    INFO("rays " << a.rays << ", near the rim " << a.near_rim << ", worst stop error " << a.worst_stop_error
                 << " mm, vertex-plane rule disagreements " << a.plane_far_disagree);
    CHECK(a.rays > 20000);
    CHECK(a.near_rim > 20);
    CHECK(a.worst_stop_error < 0.02);
    CHECK(a.far_disagree == 0);
    CHECK(a.plane_far_disagree > 100);
  }
}
