// Every bundled lens (lenses/*.lens): the ABCD matrices of the degree-1 expansion of the image
// path (the construction kit) equal those of the frontend's y–nu engine, the one polyc uses, in
// both meridians, and so does everything derived from them; the axial ray traces cleanly, and
// degree-3 expansion and per-element composition agree.
#include "compiler/optics/expansion.h"
#include "compiler/optics/trace.h"
#include "compiler/paths/light_paths.h"
#include "frontend/load.h"
#include "frontend/paraxial.h"
#include "tests/optics/expansion_paraxial.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <utility>

using namespace polyc;
using namespace polyc::optics;

namespace {
bool close(double a, double b, double rel) {
  if (std::isinf(a) || std::isinf(b)) return std::isinf(a) && std::isinf(b);
  return std::abs(a - b) <= rel * (1.0 + std::abs(a) + std::abs(b));
}

void check_same(const frontend::MeridianData& kit, const frontend::MeridianData& ynu) {
  CHECK(close(kit.matrix.a, ynu.matrix.a, 1e-9));
  CHECK(close(kit.matrix.b, ynu.matrix.b, 1e-9));
  CHECK(close(kit.matrix.c, ynu.matrix.c, 1e-9));
  CHECK(close(kit.matrix.d, ynu.matrix.d, 1e-9));
  CHECK(kit.afocal == ynu.afocal);
  for (auto [a, b] : {std::pair{kit.efl, ynu.efl},
                      {kit.bfd, ynu.bfd},
                      {kit.ffd, ynu.ffd},
                      {kit.front_principal, ynu.front_principal},
                      {kit.rear_principal, ynu.rear_principal},
                      {kit.entrance_pupil, ynu.entrance_pupil},
                      {kit.entrance_pupil_radius, ynu.entrance_pupil_radius},
                      {kit.exit_pupil, ynu.exit_pupil},
                      {kit.exit_pupil_radius, ynu.exit_pupil_radius},
                      {kit.f_number, ynu.f_number}})
    CHECK(close(a, b, 1e-8));
}
} // namespace

TEST_CASE("bundled lenses: ABCD paraxial data equals the frontend's y-nu trace", "[paraxial][lenses]") {
  const std::filesystem::path dir = std::filesystem::path(POLYC_SOURCE_DIR) / "lenses";
  int lenses = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".lens") continue;
    const LensFile file = frontend::load_lens(entry.path().string());
    const LensSystem& lens = file.lens;
    for (int zoom = 0; zoom < lens.zoom_count(); ++zoom) {
      INFO(entry.path().filename().string() << " zoom " << zoom);
      paths::PathOptions options;
      options.zoom = zoom;
      const paths::LightPath image = paths::image_path(lens, options);
      const frontend::FirstOrderData mine = testing::expansion_paraxial_data(image.path, kLambdaD_nm);
      const frontend::FirstOrderData ynu = frontend::first_order_data(lens, zoom, kLambdaD_nm);
      check_same(mine.x, ynu.x);
      check_same(mine.y, ynu.y);
      CHECK(mine.anamorphic == ynu.anamorphic);
      CHECK(mine.has_stop == ynu.has_stop);
      CHECK(mine.stop_radius == ynu.stop_radius);
      CHECK(close(mine.n_object, ynu.n_object, 1e-15));
      CHECK(close(mine.n_image, ynu.n_image, 1e-15));
      CHECK(close(mine.total_track, ynu.total_track, 1e-12));
      CHECK(close(mine.sensor_distance, ynu.sensor_distance, 1e-12));
      const frontend::ParaxialData fx = frontend::paraxial_data(lens, zoom, frontend::Meridian::X);
      const frontend::ParaxialData fy = frontend::paraxial_data(lens, zoom, frontend::Meridian::Y);
      // The frontend's "efl" is the rear focal length n_out / P (they differ only in the eye).
      CHECK(close(mine.x.rear_focal_length, fx.efl, 1e-9));
      CHECK(close(mine.y.rear_focal_length, fy.efl, 1e-9));
      CHECK(close(mine.x.bfd, fx.bfl, 1e-9));
      CHECK(close(mine.y.bfd, fy.bfl, 1e-9));
      if (mine.has_stop && !fy.afocal) {
        CHECK(close(mine.y.entrance_pupil_radius, fy.entrance_pupil_radius, 1e-9));
        // f-numbers: ours is efl / D = 1 / (2 n' u'), the frontend's f' / D; equal in air.
        if (mine.n_image == 1.0) CHECK(close(mine.y.f_number, fy.f_number, 1e-9));
      }
      // The axis is a ray of every centred lens.
      const TraceResult axis = trace(image.path, {0, 0, 0, 0, +1}, kLambdaD_nm);
      CHECK(axis.status.ok());
      CHECK(axis.ray.x == 0.0);
      ExpansionSpace space;
      space.degree = 3;
      const auto traced = expand_path(image.path, space).ray, composed = compose_path(image.path, space);
      for (int k = 0; k < 4; ++k)
        for (std::size_t i = 0; i < traced[k].size(); ++i)
          CHECK(composed[k].coefficient(i) ==
                Approx(traced[k].coefficient(i)).margin(1e-12 * (1 + std::abs(traced[k].coefficient(i)))));
    }
    ++lenses;
  }
  CHECK(lenses >= 20);
}
