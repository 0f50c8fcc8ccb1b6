// Validity outputs (walk.h ValidityValue): the series of a ghost path carry, per surface where a
// ray can be lost, the semi-aperture ratio (x² + y²)/r², the surface's own domain c²ρ², the order
// of hit and light along the ray, and the refraction radicand. Checked
// against the exact tracer on the Canon anamorphic, whose ghosts lose most of their rays: the
// polynomial's aperture ratio makes the exact vignetting decision, and the radicand's sign its
// total internal reflection decision, on most sample rays; the shared expansion builds the same
// outputs as the direct walk.
#include "compiler/paths/expand.h"
#include "compiler/paths/light_paths.h"
#include "compiler/poly/poly_system.h"
#include "frontend/load.h"
#include "tests/paths/sample_rays.h"
#include "tests/paths/test_lenses.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

using namespace polyc;

namespace {

bool is_aperture(const std::string& n) { return n.rfind("aperture", 0) == 0; }
bool is_radicand(const std::string& n) { return n.rfind("radicand", 0) == 0; }
int surface_of(const std::string& n) { // 0-based, from "aperture<K>_<n>"
  const std::size_t a = n.find_first_of("0123456789");
  return std::stoi(n.substr(a)) - 1;
}

struct Tally {
  int rays = 0;                       // exact ray reaches the sensor (maybe vignetted)
  int aperture_agree = 0;             // of those: poly and exact agree whether some aperture ratio exceeds 1
  int exact_vignetted = 0;            // of those: the exact ray passes outside some semi-aperture
  int tir = 0, tir_agree = 0;         // exact TIR; poly radicand < 0 at that surface
  int clear = 0, clear_ok = 0;        // exact ok (no TIR); no poly radicand < 0
  int missed = 0, missed_flagged = 0; // exact misses a surface; poly flags the ray as lost
  int missed_domain = 0;              // ... by a domain value > 1 or an order value < 0 at that surface
};

} // namespace

TEST_CASE("validity outputs reproduce the exact tracer's vignetting and TIR on the anamorphic", "[paths][validity]") {
  const LensFile file = frontend::parse_lens_string(test::kAnamorphic42Fx, "canon-anamorphic-42.fx");
  const LensSystem& lens = file.lens;
  Scene scene = file.scene;
  scene.degree = 3;
  paths::ExpansionSetup setup = paths::make_setup(lens, scene, 3);
  setup.validity = true;
  for (int k = 0; k < int(lens.surfaces.size()); ++k)
    if (k != lens.stop_index) setup.validity_surfaces.push_back(k); // the iris has its own clipping
  const std::vector<paths::LightPath> all = paths::enumerate_paths(lens, scene, setup.path_options);
  Tally t;
  for (std::size_t p = 1; p < all.size(); p += 41) {
    const paths::LightPath& path = all[p];
    REQUIRE(path.ghost);
    const poly::PolySystem sys = paths::expand_path(path, setup);
    std::vector<double> out(sys.outputs.size());
    for (const std::vector<double>& in : test::sample_inputs(setup, 600, 0.3)) {
      const paths::ExactOutputs e = paths::exact_outputs(path, setup, in.data());
      poly::evaluate(sys, in.data(), out.data());
      bool poly_vignetted = false, poly_tir = false;
      for (std::size_t k = 0; k < sys.outputs.size(); ++k) {
        poly_vignetted = poly_vignetted || (is_aperture(sys.outputs[k].name) && out[k] > 1.0);
        poly_tir = poly_tir || (is_radicand(sys.outputs[k].name) && out[k] < 0.0);
      }
      const optics::TraceStatus& f = e.status.fatal;
      if (f.status == optics::RayStatus::TotalInternalReflection) {
        ++t.tir;
        bool at = false;
        for (std::size_t k = 0; k < sys.outputs.size(); ++k)
          at = at || (is_radicand(sys.outputs[k].name) && surface_of(sys.outputs[k].name) == f.surface && out[k] < 0.0);
        t.tir_agree += at;
        continue;
      }
      if (f.status == optics::RayStatus::Missed) {
        ++t.missed;
        t.missed_flagged += poly_vignetted || poly_tir;
        bool at = false;
        for (std::size_t k = 0; k < sys.outputs.size(); ++k)
          at = at || (sys.outputs[k].name.rfind("domain", 0) == 0 && surface_of(sys.outputs[k].name) == f.surface &&
                      out[k] > 1.0);
        for (std::size_t k = 0; k < sys.outputs.size(); ++k)
          at = at || (sys.outputs[k].name.rfind("order", 0) == 0 && surface_of(sys.outputs[k].name) == f.surface &&
                      out[k] < 0.0);
        t.missed_domain += at;
        continue;
      }
      if (!e.status.ok()) continue;
      ++t.clear, t.clear_ok += !poly_tir;
      REQUIRE(e.values.size() == sys.outputs.size());
      bool exact_vignetted = false;
      for (std::size_t k = 0; k < sys.outputs.size(); ++k)
        exact_vignetted = exact_vignetted || (is_aperture(sys.outputs[k].name) && e.values[k] > 1.0);
      ++t.rays;
      t.exact_vignetted += exact_vignetted;
      t.aperture_agree += exact_vignetted == poly_vignetted;
    }
  }
  INFO("rays " << t.rays << " (exact vignetted " << t.exact_vignetted << "), aperture agree " << t.aperture_agree
               << "; tir " << t.tir << " agree " << t.tir_agree << "; clear " << t.clear << " ok " << t.clear_ok
               << "; missed " << t.missed << " flagged " << t.missed_flagged << " domain " << t.missed_domain);
  REQUIRE(t.rays > 1000);
  CHECK(t.exact_vignetted > t.rays / 10); // the test means something: many rays are vignetted
  // Measured (degree 3, 20 ghosts × 600 rays at 0.3 of the domain): aperture 98.0 % of 3422,
  // TIR 89.7 % of 584, no false TIR on 99.8 % of 3422, missed rays flagged lost 99.99 % of 7981
  // (by a domain or order value at the surface the exact ray misses: 65.8 %; the rest are flagged
  // at an earlier surface or by a semi-aperture).
  CHECK(t.aperture_agree >= 0.96 * t.rays);
  REQUIRE(t.tir > 100);
  CHECK(t.tir_agree >= 0.85 * t.tir);
  CHECK(t.clear_ok >= 0.98 * t.clear);
  REQUIRE(t.missed > 1000);
  CHECK(t.missed_flagged >= 0.95 * t.missed);
  CHECK(t.missed_domain >= 0.6 * t.missed);
}

TEST_CASE("the shared expansion builds the direct walk's validity outputs", "[paths][validity]") {
  const LensFile file = frontend::parse_lens_string(test::kTessarFx, "tessar.fx");
  Scene scene = file.scene;
  scene.degree = 3;
  paths::ExpansionSetup setup = paths::make_setup(file.lens, scene, 3);
  setup.validity = true;
  const std::vector<poly::PolySystem> shared = paths::expand_all(file.lens, setup, nullptr, 2);
  const std::vector<paths::LightPath> all = paths::enumerate_paths(file.lens, scene, setup.path_options);
  REQUIRE(shared.size() == all.size());
  int validity_outputs = 0;
  for (std::size_t p = 0; p < all.size(); ++p) {
    const poly::PolySystem direct = paths::expand_path(all[p], setup);
    REQUIRE(direct.outputs.size() == shared[p].outputs.size());
    std::vector<double> a(direct.outputs.size()), b(a.size());
    for (const std::vector<double>& in : test::sample_inputs(setup, 20, 0.8)) {
      poly::evaluate(direct, in.data(), a.data());
      poly::evaluate(shared[p], in.data(), b.data());
      for (std::size_t k = 0; k < a.size(); ++k) {
        REQUIRE(direct.outputs[k].name == shared[p].outputs[k].name);
        CHECK(b[k] == Approx(a[k]).margin(1e-9).epsilon(1e-9));
      }
    }
    for (const auto& o : direct.outputs) validity_outputs += is_aperture(o.name) || is_radicand(o.name);
  }
  CHECK(validity_outputs > 10 * int(all.size())); // every path carries several
}

TEST_CASE("each path keeps only its own validity surfaces, in the shared and the direct expansion",
          "[paths][validity]") {
  const LensFile file = frontend::parse_lens_string(test::kTessarFx, "tessar.fx");
  Scene scene = file.scene;
  scene.degree = 3;
  paths::ExpansionSetup full = paths::make_setup(file.lens, scene, 3);
  full.validity = true;
  full.validity_surfaces = {0, 2, 5}; // the walks record these
  const std::vector<paths::LightPath> all = paths::enumerate_paths(file.lens, scene, full.path_options);
  paths::ExpansionSetup own = full;
  // Every ghost its own subset (some none), by its ordinal; the image path is not listed and
  // keeps all three.
  for (std::size_t p = 1; p < all.size(); ++p)
    own.validity_by_path[all[p].path.name] = p % 3 == 0   ? std::vector<int>{}
                                             : p % 3 == 1 ? std::vector<int>{5}
                                                          : std::vector<int>{0, 5};
  const std::vector<poly::PolySystem> a = paths::expand_all(file.lens, full, nullptr, 2);
  const std::vector<poly::PolySystem> b = paths::expand_all(file.lens, own, nullptr, 2);
  REQUIRE(a.size() == all.size());
  REQUIRE(b.size() == all.size());
  int kept = 0, dropped = 0;
  for (std::size_t p = 0; p < all.size(); ++p) {
    const auto it = own.validity_by_path.find(all[p].path.name);
    // b's outputs are a's, less the validity outputs at surfaces the path does not keep.
    std::vector<std::size_t> in_a;
    for (std::size_t k = 0; k < a[p].outputs.size(); ++k) {
      const std::string& n = a[p].outputs[k].name;
      const bool validity = n.rfind("domain", 0) == 0 || n.rfind("order", 0) == 0 || is_radicand(n) || is_aperture(n);
      const bool keep = !validity || it == own.validity_by_path.end() ||
                        std::find(it->second.begin(), it->second.end(), surface_of(n)) != it->second.end();
      if (keep) in_a.push_back(k);
      if (validity) ++(keep ? kept : dropped);
    }
    REQUIRE(b[p].outputs.size() == in_a.size());
    const poly::PolySystem direct = paths::expand_path(all[p], own);
    REQUIRE(direct.outputs.size() == in_a.size());
    std::vector<double> va(a[p].outputs.size()), vb(b[p].outputs.size()), vd(vb.size());
    for (const std::vector<double>& in : test::sample_inputs(own, 10, 0.8)) {
      poly::evaluate(a[p], in.data(), va.data());
      poly::evaluate(b[p], in.data(), vb.data());
      poly::evaluate(direct, in.data(), vd.data());
      const paths::ExactOutputs e = paths::exact_outputs(all[p], own, in.data());
      if (e.status.ok()) REQUIRE(e.values.size() == in_a.size());
      for (std::size_t k = 0; k < in_a.size(); ++k) {
        REQUIRE(b[p].outputs[k].name == a[p].outputs[in_a[k]].name);
        REQUIRE(direct.outputs[k].name == b[p].outputs[k].name);
        CHECK(vb[k] == Approx(va[in_a[k]]).margin(1e-9).epsilon(1e-9));
        CHECK(vd[k] == Approx(vb[k]).margin(1e-9).epsilon(1e-9));
      }
    }
  }
  CHECK(kept > 20);
  CHECK(dropped > 20);
}
