// The entrance plane: the paraxial entrance pupil from the frontend's y-nu trace agrees with the
// optics core's construction kit (the pupils of the degree-1 expansion of the image path), and
// the pupil rim maps onto the stop rim.
#include "compiler/paths/expand.h"
#include "frontend/load.h"
#include "tests/optics/expansion_paraxial.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

using namespace polyc;
using namespace polyc::paths;

TEST_CASE("entrance pupil: y-nu trace equals the construction kit, for every bundled lens", "[paths][entrance]") {
  namespace fs = std::filesystem;
  if (!fs::exists(POLYC_LENS_DIR)) return;
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(POLYC_LENS_DIR)) {
    if (entry.path().extension() != ".lens") continue;
    const LensFile f = frontend::load_lens(entry.path().string());
    if (f.lens.stop_index < 0) continue;
    INFO(entry.path().filename().string());
    Scene scene = f.scene; // one wavelength, one zoom position
    scene.vary_wavelength = scene.vary_zoom = false;
    const EntrancePlane e = entrance_plane(f.lens, scene);
    PathOptions at_zoom;
    at_zoom.zoom = scene.zoom;
    const frontend::FirstOrderData kit = optics::testing::expansion_paraxial_data(image_path(f.lens, at_zoom).path,
                                                                                  scene.lambda_nm);
    CHECK(e.pupil_z_x == Approx(kit.x.entrance_pupil).epsilon(1e-9).margin(1e-9));
    CHECK(e.pupil_z_y == Approx(kit.y.entrance_pupil).epsilon(1e-9).margin(1e-9));
    if (e.parameterization == "pupil") {
      CHECK(e.radius_x == Approx(kit.x.entrance_pupil_radius).epsilon(1e-9));
      CHECK(e.radius_y == Approx(kit.y.entrance_pupil_radius).epsilon(1e-9));
    }
    ++checked;
  }
  CHECK(checked >= 20);
}

TEST_CASE("the pupil rim maps onto the stop rim, the pupil centre onto the stop centre", "[paths][entrance]") {
  const LensFile f = frontend::load_lens(std::string(POLYC_LENS_DIR) + "/brendel-tessar.lens");
  Scene scene;
  const ExpansionSetup s = make_setup(f.lens, scene, 1);
  const double stop = f.lens.surfaces[size_t(f.lens.stop_index)].semi_aperture;
  const LightPath path = image_path(f.lens, s.path_options);
  // Paraxially (tiny rays): a ray from the pupil edge, parallel to the axis, meets the stop edge;
  // a chief ray through the pupil centre meets the stop centre.
  const double eps = 1e-6;
  const std::vector<double> rim = {eps * s.plane.radius_x, 0, 0, 0};
  const std::vector<double> chief = {0, 0, eps, 0};
  const ExactOutputs a = exact_outputs(path, s, rim.data()), b = exact_outputs(path, s, chief.data());
  REQUIRE(a.status.ok());
  REQUIRE(b.status.ok());
  CHECK(a.values[2] / eps == Approx(stop).epsilon(1e-6)); // stop1_x
  CHECK(std::abs(b.values[2]) / eps < 1e-6 * stop);
}
