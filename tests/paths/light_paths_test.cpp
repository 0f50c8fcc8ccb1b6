// Path enumeration: ghost counts per lens equal the formula M(M-1)/2 over the M surfaces that can
// reflect; stop passes 1 or 3; the shared segments reassemble every ghost path event for event.
#include "compiler/paths/light_paths.h"
#include "frontend/load.h"
#include "frontend/paraxial.h"
#include "tests/paths/test_lenses.h"

#include <catch2/catch.hpp>

#include <filesystem>

using namespace polyc;
using namespace polyc::paths;

namespace {

LensSystem load_fx(const char* text, const char* name) { return frontend::parse_lens_string(text, name, "fx").lens; }

bool same_event(const optics::Event& a, const optics::Event& b) {
  return a.kind == b.kind && a.surface == b.surface && a.distance == b.distance && a.distance_t1 == b.distance_t1 &&
         a.distance_t2 == b.distance_t2 && a.shape == b.shape && a.radius == b.radius &&
         a.semi_aperture == b.semi_aperture && a.before == b.before && a.after == b.after && a.coated == b.coated;
}

} // namespace

TEST_CASE("ghost counts are M(M-1)/2 over the surfaces that can reflect", "[paths]") {
  const LensSystem tessar = load_fx(test::kTessarFx, "brendel-tessar.fx");
  const LensSystem ana = load_fx(test::kAnamorphic42Fx, "canon-anamorphic-42.fx");
  const LensSystem zoom = load_fx(test::kCanonZoomFx, "canon-zoom.fx");
  // Tessar: 8 lines, one is the iris: 7 reflecting surfaces, 21 ghosts.
  CHECK(tessar.surfaces.size() == 8);
  CHECK(reflecting_surface_count(tessar) == 7);
  CHECK(ghost_count(tessar) == 21);
  // Anamorphic: 42 lines with the iris; the paper's 861 = 42·41/2 pairs the iris too.
  CHECK(ana.surfaces.size() == 42);
  CHECK(ghost_count(ana) == 41 * 40 / 2);
  CHECK(ghost_count(zoom) == 33 * 32 / 2);
  for (const LensSystem* lens : {&tessar, &ana, &zoom}) {
    CHECK(ghost_count(*lens) == frontend::two_bounce_ghost_count(*lens));
    Scene scene;
    const auto paths = enumerate_paths(*lens, scene, {});
    CHECK(int(paths.size()) == 1 + ghost_count(*lens));
    scene.image_path = false;
    CHECK(int(enumerate_paths(*lens, scene, {}).size()) == ghost_count(*lens));
  }
}

TEST_CASE("bundled lenses: enumerated ghosts equal the formula", "[paths]") {
  namespace fs = std::filesystem;
  int lenses = 0;
  if (!fs::exists(POLYC_LENS_DIR)) return;
  for (const auto& entry : fs::directory_iterator(POLYC_LENS_DIR)) {
    if (entry.path().extension() != ".lens") continue;
    const LensFile f = frontend::load_lens(entry.path().string());
    Scene scene;
    scene.image_path = false;
    const auto paths = enumerate_paths(f.lens, scene, {});
    const int m = reflecting_surface_count(f.lens);
    INFO(entry.path().filename().string());
    CHECK(int(paths.size()) == m * (m - 1) / 2);
    ++lenses;
  }
  WARN("bundled lenses checked: " << lenses);
}

TEST_CASE("ghost paths: events, stop passes and net travel", "[paths]") {
  const LensSystem lens = load_fx(test::kTessarFx, "brendel-tessar.fx");
  const int stop = lens.stop_index;
  REQUIRE(stop == 3);
  PathOptions opt;
  opt.entrance_z = 12.5;
  const double sensor_z = lens.sensor_z();
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < j; ++i) {
      if (!can_reflect(lens, i) || !can_reflect(lens, j)) continue;
      const LightPath g = ghost_path(lens, i, j, opt);
      INFO(g.path.name);
      CHECK(g.path.name == "ghost_" + std::to_string(i + 1) + "_" + std::to_string(j + 1));
      CHECK(g.stop_passes == ((i < stop && stop < j) ? 3 : 1));
      double travel = 0;
      int reflections = 0;
      for (const auto& e : g.path.events) {
        travel += e.distance;
        reflections += e.kind == optics::EventKind::Reflect;
      }
      CHECK(reflections == 2);
      CHECK(travel == Approx(sensor_z - opt.entrance_z).margin(1e-9));
      CHECK(g.path.events.back().label == "sensor");
      CHECK(g.path.events[size_t(0)].distance == -opt.entrance_z);
      // The reflections: the first (at J) against the medium behind J, the second against the front.
      for (size_t k = 0; k < g.path.events.size(); ++k) {
        const auto& e = g.path.events[k];
        if (e.kind != optics::EventKind::Reflect) {
          CHECK(g.beyond[k] == nullptr);
          continue;
        }
        if (e.surface == j) CHECK(g.beyond[k] == &lens.surfaces[size_t(j)].medium.dispersion);
        if (e.surface == i) CHECK(g.beyond[k] == &lens.medium_before(i).dispersion);
      }
    }
  CHECK_THROWS_WITH(ghost_path(lens, 2, 3, opt), Catch::Contains("aperture stop"));
  CHECK_THROWS(ghost_path(lens, 3, 2, opt));
}

TEST_CASE("shared segments reassemble every ghost path", "[paths]") {
  for (const char* text : {test::kTessarFx, test::kAnamorphic42Fx}) {
    const LensSystem lens = load_fx(text, "lens.fx");
    PathOptions opt;
    opt.entrance_z = 7.0;
    const SharedSegments seg = shared_segments(lens, opt);
    const LightPath image = image_path(lens, opt);
    REQUIRE(seg.image.path.events.size() == image.path.events.size());
    for (size_t k = 0; k < image.path.events.size(); ++k)
      CHECK(same_event(seg.image.path.events[k], image.path.events[k]));
    const int n = int(lens.surfaces.size());
    int checked = 0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < j; ++i) {
        if (!can_reflect(lens, i) || !can_reflect(lens, j)) continue;
        const LightPath g = ghost_path(lens, i, j, opt);
        std::vector<const optics::Event*> joined;
        std::vector<const Dispersion*> beyond;
        auto add = [&](const LightPath& p, size_t b, size_t e) {
          for (size_t k = b; k < e; ++k) {
            joined.push_back(&p.path.events[k]);
            beyond.push_back(p.beyond[k]);
          }
        };
        add(seg.image, 0, seg.vertex[size_t(j)]);
        add(seg.chain[size_t(j)], 0, seg.arrive[size_t(j)][size_t(i)]);
        add(seg.turn[size_t(i)], 0, seg.turn[size_t(i)].path.events.size());
        add(seg.image, seg.leave[size_t(i)], seg.image.path.events.size());
        REQUIRE(joined.size() == g.path.events.size());
        bool same = true;
        for (size_t k = 0; k < joined.size(); ++k)
          same = same && same_event(*joined[k], g.path.events[k]) && beyond[k] == g.beyond[k];
        CHECK(same);
        ++checked;
      }
    CHECK(checked == ghost_count(lens));
  }
}

TEST_CASE("path selectors", "[paths]") {
  const LensSystem lens = load_fx(test::kTessarFx, "brendel-tessar.fx");
  CHECK_FALSE(parse_path_selector("image", lens).ghost);
  const PathSelector s = parse_path_selector("ghost:2,5", lens);
  CHECK(s.ghost);
  CHECK(s.second == 1);
  CHECK(s.first == 4);
  CHECK(parse_path_selector("ghost_1_8", lens).first == 7);
  CHECK_THROWS_WITH(parse_path_selector("ghost:5,2", lens), Catch::Contains("1 <= I < J <= 8"));
  CHECK_THROWS_WITH(parse_path_selector("ghost:2,4", lens), Catch::Contains("aperture stop"));
  CHECK_THROWS_WITH(parse_path_selector("ghost:2", lens), Catch::Contains("expected ghost:I,J"));
  CHECK_THROWS_WITH(parse_path_selector("flare", lens), Catch::Contains("unknown path"));
}

TEST_CASE("zoom thickness quadratic passes through the zoom positions", "[paths]") {
  Surface s;
  s.thickness = {8.78, 26.15, 32.85};
  const ZoomQuadratic q = zoom_quadratic(s, 3);
  CHECK(q.c0 == Approx(8.78).margin(1e-12));
  CHECK(q.c0 + 0.5 * q.c1 + 0.25 * q.c2 == Approx(26.15).margin(1e-12));
  CHECK(q.c0 + q.c1 + q.c2 == Approx(32.85).margin(1e-12));
  CHECK(q.max_residual < 1e-12);
  s.thickness = {0.86, 59.0};
  const ZoomQuadratic l = zoom_quadratic(s, 2);
  CHECK(l.c0 == 0.86);
  CHECK(l.c0 + l.c1 == Approx(59.0));
  CHECK(l.c2 == 0.0);
}

TEST_CASE("dummy surfaces (one medium on both sides) are no ghost surfaces", "[paths][dummy]") {
  // The tessar with three dummies: a plane in air in front, a plane inside the first LAK9 element
  // (LAK9 on both sides) and a curved surface in air behind the last element. They change no ray
  // but would add ghosts whose reflectance is exactly 0.
  const char* with_dummies = R"(lens "tessar with dummies" {
  surface { flat           thickness 5      medium air              semi_aperture 30   }
  surface { radius 42.97   thickness 4.9    medium LAK9 1.691/54.8  semi_aperture 19.2 }
  surface { flat           thickness 4.9    medium LAK9 1.691/54.8  semi_aperture 19.2 }
  surface { radius -115.33 thickness 2.1    medium LLF7 1.5486/45.4 semi_aperture 19.2 }
  surface { radius 306.84  thickness 4.16   medium air              semi_aperture 19.2 }
  stop {    flat           thickness 4                              semi_aperture 15   }
  surface { radius -59.06  thickness 1.87   medium SF7 1.6398/34.6  semi_aperture 17.3 }
  surface { radius 40.93   thickness 10.64  medium air              semi_aperture 17.3 }
  surface { radius 183.92  thickness 7.05   medium LAK9 1.691/54.8  semi_aperture 16.5 }
  surface { radius -48.91  thickness 10     medium air              semi_aperture 16.5 }
  surface { radius -80     thickness 69.831 medium air              semi_aperture 25   }
})";
  const LensSystem lens = frontend::parse_lens_string(with_dummies, "dummies.lens").lens;
  REQUIRE(lens.surfaces.size() == 11);
  // 1-based: 1, 3 and 11 are dummies, 6 the stop; the 7 real interfaces give C(7, 2) ghosts.
  for (int k : {0, 2, 5, 10}) {
    CHECK_FALSE(can_reflect(lens, k));
    CHECK(lens.same_medium_across(k));
  }
  CHECK(why_not_reflecting(lens, 0) == "a dummy surface, with air on both sides");
  CHECK(why_not_reflecting(lens, 2) == "a dummy surface, with LAK9 on both sides");
  CHECK(why_not_reflecting(lens, 5) == "the aperture stop, with air on both sides");
  CHECK(why_not_reflecting(lens, 1).empty());
  CHECK(reflecting_surface_count(lens) == 7);
  CHECK(ghost_count(lens) == 21);
  CHECK(frontend::two_bounce_ghost_count(lens) == 21);
  const auto paths = enumerate_paths(lens, Scene{}, {});
  REQUIRE(paths.size() == 22);
  for (const LightPath& p : paths) {
    if (!p.ghost) continue;
    INFO(p.path.name);
    CHECK(can_reflect(lens, p.first));
    CHECK(can_reflect(lens, p.second));
  }
  CHECK_THROWS_WITH(parse_path_selector("ghost:1,4", lens),
                    "path 'ghost:1,4': surface 1 cannot reflect: it is a dummy surface, with air on both sides");
  CHECK_THROWS_WITH(ghost_path(lens, 1, 2, {}),
                    "surface 3 cannot reflect: it is a dummy surface, with LAK9 on both sides");
  // A different glass with the same name is a real interface; a coated dummy still reflects nothing.
  LensSystem other = lens;
  other.surfaces[2].medium.dispersion.nd = 1.7;
  CHECK(can_reflect(other, 2));
  LensSystem coated = lens;
  coated.surfaces[0].coating.present = true;
  CHECK_FALSE(can_reflect(coated, 0));
}
