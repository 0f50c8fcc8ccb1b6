// Prints the accuracy tables of docs/accuracy.md: polynomial (degrees 1–9) vs exact trace on the
// tessar over the paper's meridional cut and the whole plausible domain.
// Run: build/tests/optics/optics_accuracy_report
#include "tests/optics/accuracy.h"

#include <cmath>
#include <cstdio>

using namespace polyc::optics;
using namespace polyc::optics::testing;

int main() {
  const AccuracySetup s = accuracy_setup();
  std::printf("object plane z = %.3f mm (1500 mm before the entrance pupil at %.3f mm), pupil radius %.3f mm,\n"
              "image plane %.3f mm behind the last vertex\n\n",
              s.object_z, s.entrance_pupil, s.pupil_radius, s.image_distance);
  const auto cut = meridional_cut(s);
  const auto domain = full_domain(s);
  struct Set {
    const char* name;
    const std::vector<Ray<double>>* rays;
    bool only_ok;
  } sets[] = {{"meridional cut, unvignetted", &cut, true},
              {"meridional cut, vignetted rays included", &cut, false},
              {"plausible domain (field disk x pupil disk, unvignetted)", &domain, true}};
  for (const Set& set : sets) {
    std::printf(
        "%s\n\n| degree | rays | max position error (um) | RMS position error (um) | max direction error | RMS direction error |\n"
        "|---:|---:|---:|---:|---:|---:|\n",
        set.name);
    for (int degree : {1, 3, 5, 7, 9}) {
      const ErrorStats e = compare(s, tessar_polynomial(s, degree), *set.rays, set.only_ok);
      std::printf("| %d | %d | %.4g | %.4g | %.3g | %.3g |\n", degree, e.rays, 1e3 * e.max_position,
                  1e3 * e.rms_position, e.max_direction, e.rms_direction);
    }
    std::printf("\n");
  }

  // The same domain split by field (object radius) and pupil radius: max position error (um).
  std::printf("plausible domain, max position error (um) by object radius and by pupil radius\n\n"
              "| degree | field 0-100 mm | 100-200 mm | 200-300 mm | pupil 0-50%% | pupil 50-100%% |\n"
              "|---:|---:|---:|---:|---:|---:|\n");
  const auto tagged = domain_rays(s);
  for (int degree : {1, 3, 5, 7, 9}) {
    const auto poly = tessar_polynomial(s, degree);
    std::vector<Ray<double>> bins[5];
    for (const DomainRay& d : tagged) {
      bins[std::min(2, int(d.field / 100.0 - 1e-9 < 0 ? 0 : (d.field - 1e-9) / 100.0))].push_back(d.ray);
      bins[d.pupil <= 0.5 ? 3 : 4].push_back(d.ray);
    }
    std::printf("| %d", degree);
    for (const auto& bin : bins) std::printf(" | %.4g", 1e3 * compare(s, poly, bin, true).max_position);
    std::printf(" |\n");
  }

  // Convergence towards the axis: error(s) for the base ray (8, -5, 0.12, 0.07) scaled by s.
  std::printf("\nconvergence: position error (mm) of ray s * (8 mm, -5 mm, 0.12, 0.07) at the first vertex,"
              " to the sensor of the image path; slope = log-log slope between neighbouring s\n\n"
              "| degree | s = 0.4 | 0.2 | 0.1 | 0.05 | slope 0.4 -> 0.2 | slope 0.2 -> 0.1 |\n"
              "|---:|---:|---:|---:|---:|---:|---:|\n");
  const TessarPath image = tessar_path();
  for (int degree : {1, 3, 5, 7, 9}) {
    ExpansionSpace space;
    space.degree = degree;
    const auto poly = expand_path(image.path, space).ray;
    double err[4];
    const double scales[4] = {0.4, 0.2, 0.1, 0.05};
    for (int i = 0; i < 4; ++i) {
      const Ray<double> r{8.0 * scales[i], -5.0 * scales[i], 0.12 * scales[i], 0.07 * scales[i], +1};
      const TraceResult ex = trace(image.path, r, polyc::kLambdaD_nm);
      const double u[4] = {r.x, r.y, r.dx, r.dy};
      err[i] = std::hypot(poly[0].evaluate(u) - ex.ray.x, poly[1].evaluate(u) - ex.ray.y);
    }
    std::printf("| %d | %.3e | %.3e | %.3e | %.3e | %.2f | %.2f |\n", degree, err[0], err[1], err[2], err[3],
                std::log(err[0] / err[1]) / std::log(2.0), std::log(err[1] / err[2]) / std::log(2.0));
  }
}
