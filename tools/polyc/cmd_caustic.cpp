// `polyc caustic LENS -o OUT.exr`: the caustic of a collimated beam through the lens on a plane
// behind it (paper Fig. 1), each ray splatted with the Gaussian footprint its neighbourhood gets
// from the polynomial's Jacobian; `--side-view Z0:Z1` the beam's meridional side view at degree 1,
// --degree and exact, stacked (paper Fig. 8), with the waist positions. EXR (W/mm² per channel)
// and a PNG preview; compiler/camera/caustic.h.
#include "commands.h"
#include "lens_input.h"

#include "compiler/camera/caustic.h"
#include "runtime/flare/image_io.h"
#include "runtime/flare/spectrum.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>

namespace {
using namespace polyc;

struct CausticOptions {
  std::string lens, format, output, png, side_view, filter = "jacobian";
  int degree = 3, pixels = 512, rays = 512, wavelengths = 1, side_rays = 4000;
  double plane_mm = 0.0, angle_deg = 0.0, radius_mm = 0.0, size_mm = 0.0, lambda_nm = 587.56, exposure = 0.0,
         side_half_mm = 0.0, filter_scale = 2.0;
  unsigned seed = 1;
  bool exact = false;
  cli::LoadFlags load;
};

// Wavelengths and their linear sRGB, normalized so that a flat spectrum of total flux Φ has
// luminance Φ.
struct CausticBand {
  std::vector<double> nm;
  std::vector<flare::Rgb> rgb;
};
CausticBand caustic_band(int count, double single_nm) {
  CausticBand b;
  if (count <= 1) {
    b.nm = {single_nm};
    b.rgb = {flare::Rgb{1.0, 1.0, 1.0}};
    return b;
  }
  double y = 0.0;
  for (int k = 0; k < count; ++k) {
    const double nm = 400.0 + 300.0 * (k + 0.5) / count;
    b.nm.push_back(nm);
    b.rgb.push_back(flare::xyz_to_linear_srgb(flare::cie1931_cmf(nm)));
    y += flare::cie1931_cmf(nm).y;
  }
  for (auto& c : b.rgb)
    for (double& v : c) v /= y;
  return b;
}

void write_caustic(const CausticOptions& o, const flare::Image& img, const std::map<std::string, std::string>& meta) {
  flare::write_exr(o.output, img, meta);
  std::string png = o.png;
  if (png.empty()) {
    png = o.output;
    const auto dot = png.rfind('.');
    png = (dot == std::string::npos ? png : png.substr(0, dot)) + ".png";
  }
  flare::ToneMap tone;
  tone.exposure_ev = o.exposure;
  flare::write_png_preview(png, img, tone);
  std::cerr << "caustic: wrote " << o.output << " and " << png << "\n";
}

int caustic_image(const CausticOptions& o, const LensSystem& lens) {
  const CausticBand b = caustic_band(o.wavelengths, o.lambda_nm);
  camera::BeamOptions bo;
  bo.degree = o.degree;
  bo.radius_mm = o.radius_mm;
  bo.dx = std::sin(o.angle_deg * std::numbers::pi / 180.0);
  bo.plane_mm = o.plane_mm;
  flare::Image img(o.pixels, o.pixels);
  double size = o.size_mm;
  camera::SplatOptions so;
  so.rays_across = o.rays;
  so.seed = o.seed;
  so.jacobian_filter = o.filter == "jacobian";
  so.filter_scale = o.filter_scale;
  double transmitted = 0, splatted = 0;
  std::size_t clipped = 0;
  for (std::size_t k = 0; k < b.nm.size(); ++k) {
    bo.lambda_nm = b.nm[k];
    const camera::Beam beam = camera::build_beam(lens, bo);
    // The image: centred on the beam's central ray, --size across (default: 1.2 × the spot).
    const camera::BeamHit centre = camera::beam_polynomial(beam, 0.0, 0.0);
    if (size <= 0.0) {
      const double r = 0.999 * beam.options.radius_mm;
      double extent = 0.05;
      for (const auto& [x0, y0] : {std::pair{r, 0.0}, std::pair{-r, 0.0}, std::pair{0.0, r}, std::pair{0.0, -r}}) {
        const camera::BeamHit rim = camera::beam_exact(beam, x0, y0);
        if (rim.passed) extent = std::max({extent, std::abs(rim.x - centre.x), std::abs(rim.y - centre.y)});
      }
      size = 2.0 * extent;
    }
    const double pitch = size / o.pixels;
    camera::FluxImage flux(o.pixels, o.pixels, centre.x - size / 2, centre.y - size / 2, pitch, pitch);
    const camera::SplatReport r = camera::splat_beam(
        beam, o.exact ? camera::BeamEvaluator::Exact : camera::BeamEvaluator::Polynomial, 0.0, flux, so);
    transmitted += r.transmitted / b.nm.size();
    splatted += r.splatted / b.nm.size();
    clipped += r.clipped;
    const double area = pitch * pitch;
    for (int j = 0; j < o.pixels; ++j)
      for (int i = 0; i < o.pixels; ++i)
        for (int c = 0; c < 3; ++c) img.pixel(i, j)[c] += flux.at(i, j) / area * b.rgb[k][std::size_t(c)];
  }
  std::cerr << "caustic: beam 1 W over " << o.rays << " rays across, " << b.nm.size() << " wavelength(s); "
            << "transmitted " << transmitted << " W, in the image " << splatted << " W";
  if (clipped) std::cerr << ", " << clipped << " footprints cut at 64 px";
  std::cerr << "\n";
  write_caustic(o, img,
                {{"lens", o.lens},
                 {"evaluator", o.exact ? "exact" : "polynomial degree " + std::to_string(o.degree)},
                 {"plane_mm", std::to_string(o.plane_mm)},
                 {"size_mm", std::to_string(size)},
                 {"units", "W/mm^2 for a 1 W beam"}});
  return cli::kOk;
}

int caustic_side_view(const CausticOptions& o, const LensSystem& lens) {
  double z0 = 0, z1 = 0;
  if (std::sscanf(o.side_view.c_str(), "%lf:%lf", &z0, &z1) != 2 || !(z1 > z0) || !(z0 >= 0.0)) {
    std::cerr << "polyc caustic: error: --side-view '" << o.side_view
              << "' is not Z0:Z1 with 0 <= Z0 < Z1 (mm behind the last vertex)\n";
    return cli::kUsage;
  }
  camera::BeamOptions bo;
  bo.radius_mm = o.radius_mm;
  bo.lambda_nm = o.lambda_nm;
  bo.dx = std::sin(o.angle_deg * std::numbers::pi / 180.0);
  const double half = o.side_half_mm > 0 ? o.side_half_mm
                                         : 1.1 * (o.radius_mm > 0 ? o.radius_mm : lens.surfaces.front().semi_aperture);
  const int width = o.pixels, height = std::max(16, o.pixels / 4), gap = 3;
  flare::Image img(width, 3 * height + 2 * gap);
  struct Panel {
    int degree;
    camera::BeamEvaluator evaluator;
    const char* name;
  };
  const std::string nth = "degree " + std::to_string(o.degree);
  const Panel panels[3] = {{1, camera::BeamEvaluator::Polynomial, "degree 1"},
                           {o.degree, camera::BeamEvaluator::Polynomial, nth.c_str()},
                           {o.degree, camera::BeamEvaluator::Exact, "exact tracer"}};
  bo.degree = 1;
  const camera::Beam first = camera::build_beam(lens, bo);
  const double paraxial = camera::axis_crossing_mm(first, 1e-3);
  const double marginal = camera::axis_crossing_mm(first, 0.999 * first.options.radius_mm);
  std::printf("# beam radius %.3f mm, lambda %.2f nm; z in mm behind the last vertex\n", first.options.radius_mm,
              o.lambda_nm);
  std::printf("paraxial focus (exact ray at 1 um)   %.4f\n", paraxial);
  std::printf("marginal focus (exact rim ray)       %.4f\n", marginal);
  std::printf("side view: top degree 1, middle %s, bottom exact; the tick marks the paraxial focus\n", nth.c_str());
  double peak = 0.0;
  std::vector<camera::FluxImage> views;
  for (const Panel& p : panels) {
    bo.degree = p.degree;
    const camera::Beam beam = camera::build_beam(lens, bo);
    const camera::BeamWaist w = camera::beam_waist(beam, p.evaluator);
    std::printf("waist, %-12s                %.4f  rms radius %.4f mm\n", p.name, w.z_mm, w.rms_mm);
    views.push_back(camera::side_view(beam, p.evaluator, z0, z1, half, width, height, o.side_rays));
    for (double v : views.back().flux) peak = std::max(peak, v);
  }
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < height; ++j)
      for (int i = 0; i < width; ++i)
        for (int c = 0; c < 3; ++c) img.pixel(i, k * (height + gap) + j)[c] = views[std::size_t(k)].at(i, j);
  // The separators: grey, with a white tick at the paraxial focus.
  const int tick = int((paraxial - z0) / (z1 - z0) * width);
  for (int k = 1; k < 3; ++k)
    for (int j = 0; j < gap; ++j)
      for (int i = 0; i < width; ++i)
        for (int c = 0; c < 3; ++c)
          img.pixel(i, k * (height + gap) - gap + j)[c] = (std::abs(i - tick) <= 1 ? 1.0 : 0.05) * peak;
  write_caustic(o, img,
                {{"lens", o.lens},
                 {"panels", "degree 1 / degree " + std::to_string(o.degree) + " / exact; columns z, rows x"},
                 {"z_range_mm", o.side_view},
                 {"paraxial_focus_mm", std::to_string(paraxial)}});
  return cli::kOk;
}

POLYC_COMMAND("caustic", "Caustic of a collimated beam through the lens, splatted with Jacobian footprints",
              [](CLI::App& sub) {
  auto o = std::make_shared<CausticOptions>();
  sub.add_option("lens", o->lens, "lens file: .lens, .fx, .dat, .zmx")->required();
  sub.add_option("--format", o->format, "input format when the extension does not tell")
      ->check(CLI::IsMember({"lens", "fx", "dat", "zmx"}));
  sub.add_option("-o,--output", o->output, "output EXR (linear, W/mm^2 for a 1 W beam)")->required();
  sub.add_option("--png", o->png, "PNG preview (default: the output with .png)");
  sub.add_option("--degree", o->degree, "degree of the beam polynomial")
      ->capture_default_str()
      ->check(CLI::Range(1, 13));
  sub.add_flag("--exact", o->exact, "trace every ray exactly (footprints from central differences)");
  sub.add_option("--plane", o->plane_mm, "the receiving plane, mm behind the lens's sensor plane (< 0: nearer)")
      ->capture_default_str();
  sub.add_option("--angle", o->angle_deg, "beam tilt in the x-z plane, degrees")
      ->capture_default_str()
      ->check(CLI::Range(-80.0, 80.0));
  sub.add_option("--radius", o->radius_mm, "beam radius at the first vertex, mm (default: the first surface's)")
      ->check(CLI::PositiveNumber);
  sub.add_option("--size", o->size_mm, "width of the image on the plane, mm (default: 2 x the rim rays' extent)")
      ->check(CLI::PositiveNumber);
  sub.add_option("--pixels", o->pixels, "image width and height in pixels (side view: its width)")
      ->capture_default_str()
      ->check(CLI::Range(16, 4096));
  sub.add_option("--rays", o->rays, "rays across the beam's diameter (stratified, jittered)")
      ->capture_default_str()
      ->check(CLI::Range(1, 8192));
  sub.add_option("--seed", o->seed, "jitter seed (0: cell centres)")->capture_default_str();
  sub.add_option("--filter", o->filter, "jacobian: Gaussian footprints from the Jacobian | point: one pixel per ray")
      ->capture_default_str()
      ->check(CLI::IsMember({"jacobian", "point"}));
  sub.add_option("--filter-scale", o->filter_scale, "footprint size over the mapped cell's")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 10.0));
  sub.add_option("--lambda", o->lambda_nm, "wavelength, nm (one wavelength)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub.add_option("--wavelengths", o->wavelengths, "spectral: this many wavelengths over 400..700 nm, a polynomial each")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  sub.add_option("--exposure", o->exposure, "PNG exposure in stops over the automatic one")->capture_default_str();
  sub.add_option("--side-view", o->side_view,
                 "Z0:Z1: the meridional side view over z in [Z0, Z1) mm behind the last vertex instead, "
                 "three panels (degree 1, --degree, exact) and the waist positions on stdout");
  sub.add_option("--side-half", o->side_half_mm, "side view: half height in x, mm (default 1.1 x the beam radius)")
      ->check(CLI::PositiveNumber);
  sub.add_option("--side-rays", o->side_rays, "side view: rays in the meridional fan")
      ->capture_default_str()
      ->check(CLI::Range(2, 1000000));
  cli::add_load_options(sub, o->load);
  sub.footer("The beam carries 1 W uniformly over its disk; each ray deposits its flux x T, spread by a "
             "Gaussian whose covariance is J (c^2/12) J^T (J = d(x, y)/d(x0, y0) of the polynomial, c the cell "
             "size), so the image's total is the transmitted flux. docs/caustics.md.");
  return [o]() -> int {
    const auto file = cli::load_lens_file(o->lens, o->format, nullptr, o->load);
    if (!file) return cli::kError;
    try {
      return o->side_view.empty() ? caustic_image(*o, file->lens) : caustic_side_view(*o, file->lens);
    } catch (const std::exception& e) {
      std::cerr << o->lens << ": error: " << e.what() << "\n";
      return cli::kError;
    }
  };
});

} // namespace
