// Expansion of light paths: the shared all-ghosts scheme equals the direct walk; ghost and image
// polynomials match the exact trace of the same path, with the error falling with degree near the
// axis like s^(N+2); wavelength and zoom as variables.
#include "compiler/paths/expand.h"
#include "compiler/poly/poly_system.h"
#include "frontend/load.h"
#include "frontend/print.h"
#include "polyc/polyc.h"
#include "tests/paths/sample_rays.h"
#include "tests/paths/test_lenses.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <map>

using namespace polyc;
using namespace polyc::paths;

namespace {

LensSystem load_fx(const char* text, const char* name) { return frontend::parse_lens_string(text, name, "fx").lens; }

// Max |poly - exact| over outputs [first, last) and rays that get through the path.
struct Error {
  double max = 0;
  int rays = 0;
};
Error max_error(const poly::PolySystem& sys, const LightPath& path, const ExpansionSetup& setup,
                const std::vector<std::vector<double>>& rays, size_t first, size_t last) {
  Error e;
  std::vector<double> out(sys.outputs.size());
  for (const auto& p : rays) {
    const ExactOutputs ex = exact_outputs(path, setup, p.data());
    if (!ex.status.ok()) continue;
    REQUIRE(ex.values.size() == sys.outputs.size());
    poly::evaluate(sys, p.data(), out.data());
    for (size_t k = first; k < last; ++k) e.max = std::max(e.max, std::abs(out[k] - ex.values[k]));
    ++e.rays;
  }
  return e;
}

double max_abs_coefficient(const poly::Output& o) {
  double m = 0;
  for (const auto& t : o.terms) m = std::max(m, std::abs(t.coefficient));
  return m;
}

} // namespace

TEST_CASE("shared expansion of all ghosts equals the direct walk of each path", "[paths][expand]") {
  for (const char* text : {test::kTessarFx, test::kCanonZoomFx}) {
    const LensSystem lens = load_fx(text, "lens.fx");
    Scene scene;
    scene.vary_wavelength = true;
    scene.out_sensor_direction = true;
    const ExpansionSetup setup = make_setup(lens, scene, 3);
    ExpandTimings timings;
    const auto shared = expand_all(lens, setup, &timings, 2);
    const auto paths = enumerate_paths(lens, scene, setup.path_options);
    REQUIRE(shared.size() == paths.size());
    CHECK(timings.compositions == ghost_count(lens));
    double worst = 0;
    for (size_t p = 0; p < paths.size(); ++p) {
      const poly::PolySystem direct = expand_path(paths[p], setup);
      REQUIRE(shared[p].name == paths[p].path.name);
      REQUIRE(direct.outputs.size() == shared[p].outputs.size());
      for (size_t k = 0; k < direct.outputs.size(); ++k) {
        REQUIRE(direct.outputs[k].name == shared[p].outputs[k].name);
        std::map<poly::Exponents, double> a, b;
        for (const auto& t : direct.outputs[k].terms) a[t.exponents] = t.coefficient;
        for (const auto& t : shared[p].outputs[k].terms) b[t.exponents] = t.coefficient;
        const double scale = std::max(1.0, max_abs_coefficient(direct.outputs[k]));
        for (const auto& [e, c] : a) worst = std::max(worst, std::abs(c - b[e]) / scale);
        for (const auto& [e, c] : b) worst = std::max(worst, std::abs(c - a[e]) / scale);
      }
    }
    // Composition and the direct walk round differently; relative to the largest coefficient.
    CHECK(worst < 1e-10);
  }
}

TEST_CASE("shared expansion of a subset of the ghosts equals the full one for those ghosts", "[paths][expand]") {
  // polyflare --clip-surfaces auto expands only the ghosts it clips again, with validity outputs.
  const LensSystem lens = load_fx(test::kCanonZoomFx, "canon-zoom.fx");
  Scene scene;
  scene.vary_wavelength = true;
  ExpansionSetup setup = make_setup(lens, scene, 3);
  setup.validity = true;
  const auto all = expand_all(lens, setup, nullptr, 2);
  const auto paths = enumerate_paths(lens, scene, setup.path_options);
  REQUIRE(all.size() == paths.size());
  std::vector<std::pair<int, int>> some; // (I, J) 0-based: every seventh ghost, the last among them
  std::vector<std::size_t> at;
  for (std::size_t p = 0; p < paths.size(); ++p)
    if (paths[p].ghost && (p % 7 == 3 || p + 1 == paths.size()))
      some.emplace_back(paths[p].second, paths[p].first), at.push_back(p);
  REQUIRE(some.size() > 5);
  setup.scene.image_path = false;
  ExpandTimings timings;
  const auto subset = expand_all(lens, setup, &timings, 2, &some);
  REQUIRE(subset.size() == at.size());
  CHECK(timings.compositions == int(at.size()));
  for (std::size_t q = 0; q < at.size(); ++q) {
    const poly::PolySystem& a = all[at[q]];
    REQUIRE(subset[q].name == a.name);
    REQUIRE(subset[q].outputs.size() == a.outputs.size());
    for (std::size_t k = 0; k < a.outputs.size(); ++k) {
      CHECK(subset[q].outputs[k].name == a.outputs[k].name);
      REQUIRE(subset[q].outputs[k].terms.size() == a.outputs[k].terms.size());
      for (std::size_t t = 0; t < a.outputs[k].terms.size(); ++t)
        CHECK(subset[q].outputs[k].terms[t].coefficient == a.outputs[k].terms[t].coefficient); // the same arithmetic
    }
  }
}

TEST_CASE("ghost polynomials match the exact trace of the same path; the error falls with degree", "[paths][expand]") {
  const LensSystem lens = load_fx(test::kTessarFx, "brendel-tessar.fx");
  Scene scene;
  const ExpansionSetup s1 = make_setup(lens, scene, 1);
  // A ghost through the stop three times, one behind the stop, one in front, and the image path.
  for (auto [i, j] : {std::pair{1, 5}, std::pair{4, 7}, std::pair{0, 2}, std::pair{-1, -1}}) {
    const LightPath path = i < 0 ? image_path(lens, s1.path_options) : ghost_path(lens, i, j, s1.path_options);
    INFO(path.path.name);
    const size_t outputs = 2 + 2 * size_t(path.stop_passes); // x, y and the stop positions
    double previous_error = 1e300;
    for (int degree : {1, 3, 5, 7}) {
      const ExpansionSetup s = make_setup(lens, scene, degree);
      const poly::PolySystem sys = expand_path(path, s);
      // Rotational symmetry: the first neglected degree is N + 2, so halving s divides the error
      // by about 2^(N+2) near the axis. The pair of scales keeps the error well above rounding.
      const double s_far = degree <= 3 ? 0.04 : 0.1;
      const Error a = max_error(sys, path, s, test::sample_inputs(s, 40, s_far), 0, outputs);
      const Error b = max_error(sys, path, s, test::sample_inputs(s, 40, s_far / 2), 0, outputs);
      REQUIRE(a.rays == 40);
      REQUIRE(b.rays == 40);
      const double slope = std::log2(a.max / b.max);
      INFO("degree " << degree << ": max error " << a.max << " mm at s=" << s_far << ", " << b.max
                     << " at s/2: log2 ratio " << slope);
      CHECK(slope > degree + (degree <= 5 ? 1.5 : 0.0));
      // At a fixed scale the error falls with degree.
      const Error c = max_error(sys, path, s, test::sample_inputs(s, 40, 0.1), 0, outputs);
      CHECK(c.max < previous_error / 4);
      previous_error = c.max;
    }
  }
}

TEST_CASE("all ghosts of the tessar at degree 5 stay within the truncation error near the axis", "[paths][expand]") {
  const LensSystem lens = load_fx(test::kTessarFx, "brendel-tessar.fx");
  Scene scene;
  scene.image_path = false;
  const ExpansionSetup s3 = make_setup(lens, scene, 3), s5 = make_setup(lens, scene, 5);
  const auto sys3 = expand_all(lens, s3), sys5 = expand_all(lens, s5);
  const auto paths = enumerate_paths(lens, scene, s5.path_options);
  // Ghosts are far more nonlinear than the image path (several are close to a caustic), so
  // "near the axis" is s = 0.1 of the pupil and field here.
  const auto rays = test::sample_inputs(s5, 30, 0.1);
  for (size_t p = 0; p < paths.size(); ++p) {
    INFO(paths[p].path.name);
    const Error e3 = max_error(sys3[p], paths[p], s3, rays, 0, 2);
    const Error e5 = max_error(sys5[p], paths[p], s5, rays, 0, 2);
    INFO("degree 3: " << e3.max << " mm, degree 5: " << e5.max << " mm");
    CHECK(e3.rays == 30);
    CHECK(e5.max < e3.max / 3);
    CHECK(e5.max < 5e-3);
  }
}

TEST_CASE("wavelength as a variable: the polynomial follows the exact trace across the band", "[paths][expand]") {
  const LensSystem lens = load_fx(test::kTessarFx, "brendel-tessar.fx");
  Scene scene;
  scene.vary_wavelength = true;
  scene.lambda_min_nm = 440;
  scene.lambda_max_nm = 660;
  const ExpansionSetup s = make_setup(lens, scene, 5);
  REQUIRE(s.inputs.size() == 5);
  CHECK(s.inputs[4].name == "lambda");
  CHECK(s.inputs[4].offset == 550);
  CHECK(s.inputs[4].scale == 110);
  const LightPath path = ghost_path(lens, 1, 5, s.path_options);
  const poly::PolySystem sys = expand_path(path, s);
  for (double u : {-1.0, 0.0, 1.0}) {
    const Error e = max_error(sys, path, s, test::sample_inputs(s, 20, 0.05, u), 0, 2);
    INFO("lambda " << 550 + 110 * u << " nm: " << e.max);
    CHECK(e.rays == 20);
    // At the band edges the λ part of the truncation dominates (1/λ² over ±20 %).
    CHECK(e.max < (u == 0.0 ? 1e-4 : 2e-3));
  }
  // The terms without λ are the fixed-wavelength expansion at the band centre.
  Scene fixed;
  fixed.lambda_nm = 550;
  const ExpansionSetup f = make_setup(lens, fixed, 5);
  const poly::PolySystem at_centre = expand_path(ghost_path(lens, 1, 5, f.path_options), f);
  for (size_t k = 0; k < 2; ++k) {
    std::map<poly::Exponents, double> a;
    for (const auto& t : at_centre.outputs[k].terms) a[t.exponents] = t.coefficient;
    const double scale = max_abs_coefficient(at_centre.outputs[k]);
    int compared = 0;
    for (const auto& t : sys.outputs[k].terms) {
      if (t.exponents[4] != 0) continue;
      CHECK(std::abs(t.coefficient - a[t.exponents]) < 1e-12 * scale);
      ++compared;
    }
    CHECK(compared == int(at_centre.outputs[k].terms.size()));
  }
  // Dispersion shows: the ghost lands elsewhere at the band edges.
  std::vector<double> lo = {2, 1, 0.01, 0, 440}, hi = {2, 1, 0.01, 0, 660}, out_lo(sys.outputs.size()),
                      out_hi(sys.outputs.size());
  poly::evaluate(sys, lo.data(), out_lo.data());
  poly::evaluate(sys, hi.data(), out_hi.data());
  CHECK(std::abs(out_lo[0] - out_hi[0]) > 1e-3);
}

TEST_CASE("zoom as a variable: thickness quadratic in t, exact at the zoom positions", "[paths][expand]") {
  const LensSystem lens = load_fx(test::kCanonZoomFx, "canon-zoom.fx");
  REQUIRE(lens.zoom_count() == 3);
  Scene scene;
  scene.vary_zoom = true;
  double previous = 1e300;
  for (int degree : {3, 5, 7}) {
    const ExpansionSetup s = make_setup(lens, scene, degree);
    REQUIRE(s.layout.zoom == 4);
    const LightPath path = image_path(lens, s.path_options);
    const poly::PolySystem sys = expand_path(path, s);
    double worst = 0;
    for (int z = 0; z < 3; ++z) {
      // The same rays through the fixed-zoom path at position z.
      Scene fixed;
      fixed.zoom = z;
      ExpansionSetup f = make_setup(lens, fixed, degree);
      f.path_options.entrance_z = s.path_options.entrance_z; // same entrance plane
      const LightPath fixed_path = image_path(lens, f.path_options);
      for (const auto& p : test::sample_inputs(s, 10, 0.05, double(z) - 1.0)) {
        const ExactOutputs a = exact_outputs(path, s, p.data());
        const ExactOutputs b = exact_outputs(fixed_path, f, p.data());
        REQUIRE(a.status.ok());
        CHECK(a.values[0] == Approx(b.values[0]).margin(1e-9));
        std::vector<double> out(sys.outputs.size());
        poly::evaluate(sys, p.data(), out.data());
        worst = std::max(worst, std::abs(out[0] - a.values[0]));
      }
    }
    INFO("degree " << degree << ": " << worst << " mm");
    // The zoom moves groups by up to 24 mm: t enters strongly, and the error falls with degree.
    CHECK(worst < previous / 3);
    previous = worst;
  }
  CHECK(previous < 1e-4);
}

TEST_CASE("setup errors are clear", "[paths][expand]") {
  const LensSystem lens = load_fx(test::kTessarFx, "brendel-tessar.fx");
  Scene scene;
  CHECK_THROWS_WITH(make_setup(lens, scene, 16), Catch::Contains("degree 16 out of range 0..15"));
  scene.vary_zoom = true;
  CHECK_THROWS_WITH(make_setup(lens, scene, 3), Catch::Contains("single zoom position"));
  scene.vary_zoom = false;
  scene.vary_wavelength = true;
  scene.lambda_min_nm = scene.lambda_max_nm = 500;
  CHECK_THROWS_WITH(make_setup(lens, scene, 3), Catch::Contains("band is empty"));
}

TEST_CASE("the setup prints its degree, inputs, entrance plane, outputs and path options", "[paths][expand]") {
  const LensSystem lens = load_fx(test::kTessarFx, "brendel-tessar.fx");
  Scene scene;
  scene.vary_wavelength = true; // 440..660 nm: centre 550, half band 110
  scene.out_jacobian = true;
  const ExpansionSetup setup = make_setup(lens, scene, 5);
  const std::string text = to_text(setup);
  INFO(text);
  using frontend::format_number;
  CHECK(text.rfind("setup: degree 5, 5 inputs\n", 0) == 0);
  CHECK_THAT(text, Catch::Contains("  input x: offset 0, scale " + format_number(setup.plane.radius_x) + "\n"));
  CHECK_THAT(text, Catch::Contains("  input dy: offset 0, scale " + format_number(setup.plane.max_dy) + "\n"));
  CHECK_THAT(text, Catch::Contains("  input lambda: offset 550, scale 110\n"));
  CHECK_THAT(text, Catch::Contains("  fixed zoom position 0\n"));
  CHECK_THAT(text, !Catch::Contains("fixed lambda"));
  CHECK_THAT(text, Catch::Contains("entrance plane: pupil at z " + format_number(setup.plane.z) + " mm"));
  CHECK_THAT(text,
             Catch::Contains("outputs: x, y, stop1_x, stop1_y ... per stop pass, T, jac_x_<input>, jac_y_<input>\n"));
  CHECK_THAT(text, Catch::Contains("path options: entrance z " + format_number(setup.path_options.entrance_z) +
                                   " mm, zoom position 0\n"));
  // The tessar's pupil lies 13.84 mm behind its first vertex, 18.33 mm in radius (optics.md).
  CHECK(setup.plane.z == Approx(13.84).margin(0.01));
  CHECK(setup.plane.radius_x == Approx(18.33).margin(0.01));
  // Deterministic: the same scene prints the same text.
  CHECK(to_text(make_setup(lens, scene, 5)) == text);

  scene.vary_wavelength = false;
  scene.out_jacobian = false;
  scene.out_stop_passes = false;
  scene.out_sensor_direction = true;
  scene.parameterization = "vertex";
  const std::string vertex = to_text(make_setup(lens, scene, 3));
  INFO(vertex);
  CHECK(vertex.rfind("setup: degree 3, 4 inputs\n", 0) == 0);
  CHECK_THAT(vertex, Catch::Contains("  fixed lambda 587.56 nm\n"));
  CHECK_THAT(vertex, Catch::Contains("entrance plane: vertex at z 0 mm"));
  CHECK_THAT(vertex, Catch::Contains("outputs: x, y, dx, dy, T\n"));
}

TEST_CASE("the paths stage's variables are the construction kit's space", "[paths][expand]") {
  const LensSystem lens = load_fx(test::kCanonZoomFx, "canon-zoom.fx");
  Scene scene;
  scene.vary_wavelength = true;
  scene.vary_zoom = true;
  const ExpansionSetup setup = make_setup(lens, scene, 3);
  const optics::ExpansionSpace space = expansion_space(setup);
  CHECK(space.degree == 3);
  CHECK(space.variables() == setup.layout.count);
  CHECK(space.lambda_variable() == setup.layout.lambda);
  CHECK(space.zoom_variable() == setup.layout.zoom);
  const std::vector<poly::Variable> inputs = space.inputs();
  REQUIRE(inputs.size() == setup.inputs.size());
  for (std::size_t v = 0; v < inputs.size(); ++v) {
    CHECK(inputs[v].name == setup.inputs[v].name);
    CHECK(inputs[v].offset == setup.inputs[v].offset);
    CHECK(inputs[v].scale == setup.inputs[v].scale);
  }
  CHECK(setup.inputs[size_t(setup.layout.zoom)].name == POLYC_INPUT_ZOOM);
  CHECK(setup.inputs[size_t(setup.layout.zoom)].offset == 0.5);
  CHECK(setup.inputs[size_t(setup.layout.lambda)].offset == 550.0);
}

TEST_CASE("every bundled lens: all paths expand and follow the exact trace near the axis", "[paths][expand][lenses]") {
  namespace fs = std::filesystem;
  if (!fs::exists(POLYC_LENS_DIR)) return;
  int lenses = 0;
  for (const auto& entry : fs::directory_iterator(POLYC_LENS_DIR)) {
    if (entry.path().extension() != ".lens") continue;
    const LensFile f = frontend::load_lens(entry.path().string());
    INFO(entry.path().filename().string());
    Scene scene;
    scene.vary_wavelength = true;
    const ExpansionSetup s = make_setup(f.lens, scene, 3);
    const auto systems = expand_all(f.lens, s);
    const auto paths = enumerate_paths(f.lens, scene, s.path_options);
    REQUIRE(systems.size() == paths.size());
    // A few rays very near the axis (1 % of pupil and field): there the degree-3 truncation error
    // is a small fraction of the path's spread for every path of every lens.
    const auto rays = test::sample_inputs(s, 4, 0.01);
    int failures = 0;
    double worst = 0;
    std::string worst_path;
    for (size_t p = 0; p < paths.size(); ++p) {
      const Error e = max_error(systems[p], paths[p], s, rays, 0, 2);
      if (e.rays < int(rays.size())) ++failures;
      // Relative to the linear term's size: ghosts can spread over metres.
      double scale = 0;
      for (const auto& t : systems[p].outputs[0].terms) scale = std::max(scale, std::abs(t.coefficient));
      const double rel = e.max / std::max(scale * 0.01, 1e-9);
      if (rel > worst) worst = rel, worst_path = paths[p].path.name;
    }
    INFO("worst relative error " << worst << " on " << worst_path << "; rays lost on " << failures << " paths");
    CHECK(worst < 1e-2);
    // A few ghosts come to a focus inside the lens and fan out so steeply that even rays at 1 %
    // of the pupil meet total internal reflection or miss a surface (the anamorphic, fisheyes).
    CHECK(failures <= int(paths.size()) / 10);
    ++lenses;
  }
  CHECK(lenses >= 20);
}
