// Images through a lens (tools/lens_image, `polyc image`): the render through the camera
// polynomial equals the render through the exact inverse within the noise floor of two seeds,
// a white scene reads 1 at the frame centre, and the scene pieces (plane, targets, RGB spectra,
// pictures) do what they say, with clear errors for bad input.
#include "tools/lens_image/image_bins.h"
#include "tools/lens_image/lens_image.h"

#include "compiler/camera/exact_inverse.h"
#include "frontend/load.h"
#include "runtime/flare/image_io.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace polyc;
using namespace polyc::lens_image;

namespace {

LensSystem lens_focused(const std::string& file, double focus_mm) {
  frontend::LoadOptions o;
  o.focus_mm = focus_mm;
  return frontend::load_lens(std::string(POLYC_LENS_DIR) + "/" + file, "", o).lens;
}

camera::CameraPolynomial camera_for(const std::string& file, int degree) {
  camera::CameraOptions co;
  co.degree = degree;
  co.lambda_min_nm = 400, co.lambda_max_nm = 700, co.lambda_nm = 550;
  return camera::build_camera(lens_focused(file, 2000), co);
}

// A 24 × 16 px frame of the full-frame sensor, 16 samples per pixel, the lens focused on the
// scene at 2 m (700 mm wide), wavelength an input over 400..700 nm.
struct Setup {
  Setup(const std::string& file, const Target& target, int degree)
      : camera(camera_for(file, degree)), scene{PlaneGeometry{2000, 0, 700, 700.0 * 16 / 24}, SceneContent(target)} {
    exposure = exposure_for(camera, weights, 550);
    options.film.width = 24, options.film.height = 16, options.film.sensor_width_mm = 36;
    options.samples_per_pixel = 16;
    options.threads = 2;
  }
  camera::CameraPolynomial camera;
  flare::Spectrum light = flare::Spectrum::table({{400, 1}, {700, 1}});
  flare::SpectralWeights weights{light, 1.0};
  Exposure exposure;
  lens_image::Scene scene;
  RenderOptions options;
};

flare::Image draw(const Setup& s, const camera::JitCamera* jit, std::uint64_t seed) {
  RenderOptions o = s.options;
  o.seed = seed;
  return render(s.camera, jit, s.scene, s.weights, s.exposure, o);
}

} // namespace

TEST_CASE("lens image: the polynomial render equals the exact-inverse render within the noise floor",
          "[lens_image][camera]") {
  // Bins of 4 × 4 px (6 × 4 bins). Measured (degree 7 Taylor, checkerboard:12 in focus at 2 m):
  // tessar noise floor 0.020, polynomial vs reference (other seed) 0.021, same seed 0.0016;
  // double Gauss 0.022, 0.022, 0.0027.
  const Target checker = Target::parse("checkerboard:12");
  for (const char* file : {"brendel-tessar.lens", "double-gauss.lens"}) {
    INFO(file);
    const Setup s(file, checker, 7);
    const camera::JitCamera jit(s.camera, codegen::Precision::f32);
    const flare::Image poly1 = draw(s, &jit, 1), ref1 = draw(s, nullptr, 1), ref2 = draw(s, nullptr, 2);
    const double noise = binned_relative_l1(ref1, ref2, 4);
    const double across = binned_relative_l1(poly1, ref2, 4);
    const double same_seed = binned_relative_l1(poly1, ref1, 4);
    CHECK(noise > 0.01); // two seeds do differ: the floor is real
    CHECK(noise < 0.2);
    // The polynomial's image is as far from the reference as another seed of the reference is.
    CHECK(across < 1.25 * noise);
    // With the same samples the noise cancels: what is left is the polynomial's own error.
    CHECK(same_seed < 0.25 * noise);
  }
}

TEST_CASE("lens image: a white scene reads 1 at the frame centre and falls off towards the corners",
          "[lens_image][camera]") {
  const Setup s("brendel-tessar.lens", Target::parse("white"), 7);
  const camera::JitCamera jit(s.camera, codegen::Precision::f32);
  const flare::Image image = draw(s, &jit, 3);
  // The four centre pixels (white-balanced: every channel the same).
  for (int c = 0; c < 3; ++c) {
    double centre = 0;
    for (int j = 7; j <= 8; ++j)
      for (int i = 11; i <= 12; ++i) centre += image.pixel(i, j)[c] / 4;
    CHECK(centre == Approx(1.0).epsilon(0.03));
  }
  // Vignetting and cos^4: the 2 × 2 corner block's luminance is the exact relative illumination
  // at its centre (sensor point (−16.5, −10.5) mm), E/L there over E/L on the axis.
  std::vector<camera::CameraSample> stop;
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 32; ++i) {
      camera::CameraSample c{-16.5, -10.5, -1 + (i + 0.5) / 16, -1 + (j + 0.5) / 16, 550, s.camera.geometry.focus_mm};
      if (c.u * c.u + c.v * c.v <= 1) stop.push_back(c);
    }
  std::vector<camera::CameraRay> rays(stop.size());
  camera::evaluate_exact(s.camera, stop, rays);
  double irradiance = 0;
  for (const auto& r : rays) irradiance += r.status == camera::CameraStatus::Ok ? r.weight : 0.0;
  const double relative = irradiance / rays.size() / s.exposure.axial_irradiance;
  double corner = 0;
  for (int j = 0; j <= 1; ++j)
    for (int i = 0; i <= 1; ++i) {
      const double* p = image.pixel(i, j);
      corner += (0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]) / 4;
    }
  CHECK(relative < 0.95);
  CHECK(corner == Approx(relative).epsilon(0.05));
}

TEST_CASE("lens image: the plane meets rays where geometry says, upright for an inverting lens", "[lens_image]") {
  const PlaneGeometry plane{1000, 0, 400, 200};
  // A ray from the axis at 0.1 rad towards +x meets the plane at x = 1000 tan: left of centre.
  const double dx = std::sin(0.1);
  const auto hit = intersect(plane, 0, 0, dx, 0);
  REQUIRE(hit);
  CHECK(hit->s == Approx(0.5 - 1000 * std::tan(0.1) / 400).margin(1e-12));
  CHECK(hit->t == Approx(0.5).margin(1e-12));
  // Away from the plane (dz would have to be > 0): no hit.
  CHECK_FALSE(intersect(plane, 0, 0, 1.0, 0).has_value());
  // Tilted 30°: the axis still meets the centre, a ray upwards meets it farther out.
  const PlaneGeometry tilted{1000, 30, 400, 400};
  const auto centre = intersect(tilted, 0, 0, 0, 0);
  REQUIRE(centre);
  CHECK(centre->s == Approx(0.5));
  CHECK(centre->t == Approx(0.5));
  // Upwards at angle b: the plane's point at height v has y = v cos a, z = −D − v sin a, so
  // tan b = v cos a / (D + v sin a).
  const double b = 0.05, a = std::numbers::pi / 6;
  const double v = 1000 * std::tan(b) / (std::cos(a) - std::tan(b) * std::sin(a));
  const auto up = intersect(tilted, 0, 0, 0, std::sin(b));
  REQUIRE(up);
  CHECK(up->t == Approx(0.5 - v / 400).margin(1e-9));
}

TEST_CASE("lens image: a scene plane inside the lens, or a bad size or tilt, is refused", "[lens_image]") {
  const LensSystem lens = lens_focused("brendel-tessar.lens", 2000);
  CHECK_NOTHROW(check_plane({2000, 0, 700, 466}, lens, 0));
  CHECK_THROWS_WITH(check_plane({-5, 0, 700, 466}, lens, 0), Catch::Contains("positive length"));
  CHECK_THROWS_WITH(check_plane({2000, 85, 700, 466}, lens, 0), Catch::Contains("within ±80°"));
  CHECK_THROWS_WITH(check_plane({2000, 0, 0, 466}, lens, 0), Catch::Contains("size must be positive"));
  // A convex front vertex reaches nothing in front of it; a front cylinder concave towards the
  // scene (R = −128.3 mm over a 40 mm semi-aperture) reaches its sag, 6.4 mm, in front.
  CHECK(lens_front_reach(lens, 0) == 0.0);
  const LensSystem concave = frontend::load_lens(std::string(POLYC_LENS_DIR) + "/tessar-anamorphic-ii.lens").lens;
  const double reach = lens_front_reach(concave, 0);
  CHECK(reach == Approx(128.3 - std::sqrt(128.3 * 128.3 - 40.0 * 40.0)).epsilon(1e-9));
  CHECK_THROWS_WITH(check_plane({0.5 * reach, 0, 100, 100}, concave, 0), Catch::Contains("lies inside the lens"));
  CHECK_NOTHROW(check_plane({reach + 1, 0, 100, 100}, concave, 0));
  // Tilted steeply near the lens, its near side cuts through the front element.
  CHECK_THROWS_WITH(check_plane({10, 70, 100, 100}, lens, 0), Catch::Contains("lies inside the lens"));
}

TEST_CASE("lens image: RGB becomes band spectra whose colour under the light is that RGB", "[lens_image]") {
  const flare::Spectrum light = flare::Spectrum::table({{400, 1}, {700, 1}});
  const RgbUpsampling up(light);
  REQUIRE(up.inverted());
  // Grey stays flat: the bands sum to one and white mixes to (1, 1, 1).
  for (double nm : {410.0, 489.0, 530.0, 600.0, 690.0}) {
    const auto b = RgbUpsampling::bands(nm);
    CHECK(b[0] + b[1] + b[2] == Approx(1.0));
  }
  const auto white = up.mix({0.5, 0.5, 0.5});
  for (double m : white) CHECK(m == Approx(0.5).epsilon(1e-9));
  // Round trip of a saturated colour: integrate its spectrum under the light, white-balanced.
  const std::array<double, 3> rgb = {0.8, 0.3, 0.1};
  const auto mix = up.mix(rgb);
  double colour[3] = {}, balance[3] = {};
  for (double nm = 400; nm <= 700; nm += 0.5) {
    const flare::Rgb cmf = flare::xyz_to_linear_srgb(flare::cie1931_cmf(nm));
    for (int c = 0; c < 3; ++c) colour[c] += cmf[c] * RgbUpsampling::reflectance(mix, nm), balance[c] += cmf[c];
  }
  for (int c = 0; c < 3; ++c) CHECK(colour[c] / balance[c] == Approx(rgb[c]).margin(1e-6));
  // A single line cannot tell the bands apart: the RGB is the mix.
  const RgbUpsampling line(flare::Spectrum::monochromatic(550));
  CHECK_FALSE(line.inverted());
}

TEST_CASE("lens image: targets parse and draw what they name; bad target text is refused", "[lens_image]") {
  const Target checker = Target::parse("checkerboard:4");
  CHECK(checker.radiance(0.51, 0.51, 0.5) == 1.0);
  CHECK(checker.radiance(0.49, 0.51, 0.5) == 0.0);
  CHECK(checker.radiance(0.76, 0.51, 0.5) == 0.0);
  const Target dots = Target::parse("points:3x2:0.01");
  CHECK(dots.radiance(0.5, 0.25, 1.0) == 1.0);
  CHECK(dots.radiance(0.5 + 0.02, 0.25, 1.0) == 0.0);
  const Target star = Target::parse("siemens:8");
  CHECK(star.radiance(0.5 + 0.1 * std::cos(0.1), 0.5 + 0.1 * std::sin(0.1), 1.0) !=
        star.radiance(0.5 + 0.1 * std::cos(0.1 + std::numbers::pi / 8),
                      0.5 + 0.1 * std::sin(0.1 + std::numbers::pi / 8), 1.0));
  CHECK(Target::parse("white").radiance(0.3, 0.7, 1.0) == 1.0);
  CHECK_THROWS_WITH(Target::parse("checkerboard:0"), Catch::Contains("whole number from 1"));
  CHECK_THROWS_WITH(Target::parse("points:7"), Catch::Contains("points:COLUMNSxROWS"));
  CHECK_THROWS_WITH(Target::parse("points:7x5:0.9"), Catch::Contains("dot radius"));
  CHECK_THROWS_WITH(Target::parse("stars"), Catch::Contains("unknown target"));
}

TEST_CASE("lens image: pictures load from PNG and EXR; missing and damaged files are named", "[lens_image]") {
  const auto dir = std::filesystem::temp_directory_path() / "polyc_lens_image_test";
  std::filesystem::create_directories(dir);
  flare::Image img(2, 1);
  img.pixel(0, 0)[0] = 1.0, img.pixel(1, 0)[2] = 0.25;
  flare::write_exr((dir / "p.exr").string(), img, {});
  const Picture exr = Picture::read((dir / "p.exr").string());
  CHECK(exr.width() == 2);
  CHECK(exr.image().pixel(1, 0)[2] == Approx(0.25));
  // The preview writer's PNG read back: the filmic curve of 0 is 0, of a large value near 1.
  flare::Image bright(1, 1);
  bright.pixel(0, 0)[1] = 1e6;
  flare::ToneMap tone;
  tone.automatic = false;
  flare::write_png_preview((dir / "p.png").string(), bright, tone);
  const Picture png = Picture::read((dir / "p.png").string());
  CHECK(png.image().pixel(0, 0)[0] == Approx(0.0).margin(1e-9));
  CHECK(png.image().pixel(0, 0)[1] == Approx(1.0).margin(0.01));
  CHECK_THROWS_WITH(Picture::read((dir / "missing.png").string()), Catch::Contains("cannot open the picture"));
  std::ofstream((dir / "bad.png").string()) << "not a png at all";
  CHECK_THROWS_WITH(Picture::read((dir / "bad.png").string()), Catch::Contains("not a readable PNG"));
  std::ofstream((dir / "bad.exr").string()) << "not an exr";
  CHECK_THROWS_WITH(Picture::read((dir / "bad.exr").string()), Catch::Contains("bad.exr: error:"));
  CHECK_THROWS_WITH(Picture::read((dir / "p.jpg").string()), Catch::Contains("unknown picture format 'jpg'"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("lens image: binned L1 sums bins before comparing", "[lens_image]") {
  flare::Image a(2, 2), b(2, 2);
  a.pixel(0, 0)[0] = 1, b.pixel(1, 1)[0] = 1; // the same energy in one 2 × 2 bin
  CHECK(binned_relative_l1(a, b, 2) == 0.0);
  CHECK(binned_relative_l1(a, b, 1) == Approx(2.0));
  CHECK_THROWS(binned_relative_l1(a, flare::Image(3, 2), 1));
}
