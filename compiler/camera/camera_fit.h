// Domain-fitted camera polynomials: the Taylor camera's monomials refitted (compiler/fit, least
// squares or minimax) to the exact inverse over the whole sensor × aperture disk, so the error is
// spread over the domain instead of growing away from the axis.
#pragma once
#include "compiler/camera/camera.h"
#include "compiler/fit/fit.h"
#include "compiler/fit/select.h"

#include <functional>
#include <string>

namespace polyc::camera {

struct CameraFitOptions {
  fit::Norm norm = fit::Norm::Minimax;
  int samples = 0;   // training samples (sensor × aperture, exact status ok); 0: 4 per coefficient
  unsigned seed = 2; // of the training samples (measure_accuracy uses seed 1)
  // Also refit the aperture outputs, to the exact (x² + y²)/r² of the solved rays that are ok or
  // vignetted (the vignetting edge is in that domain); false: they keep their Taylor terms.
  bool apertures = false;
  // > 0: a sparse fit (compiler/fit/select.h): the terms of x, y, the direction, T, weight (and z)
  // chosen from every mirror-symmetric monomial to sparse_degree by orthogonal matching pursuit
  // per FLOP, so that the whole camera system (apertures and circle included, as they stand) costs
  // at most flop_budget FLOPs per ray (fit::cost_of); then refitted in `norm` on those terms.
  std::size_t flop_budget = 0;
  int sparse_degree = 11;
  // The direction outputs' weight in the pursuit relative to the positions (mm²); 0: the square of
  // ∂x_sensor/∂direction on the axis (about the focal length for dx, twice it for sx), so that a
  // direction error weighs what it moves the landing point on the sensor.
  double direction_weight = 0.0;
  // The positions' (x, y, z) weight, per mm² (T and weight count 10⁻³ as 1 µm). Focused at
  // infinity, a position error at the front hardly moves the landing point: 0.01 hands the FLOPs
  // to the direction (fisheye-ii: 4.94 → 4.89 µm at degree 13, 2.40 µm at degree 15; docs/camera.md).
  double position_weight = 0.01;
  // Optional: one line per stage (sampling, the selection, the refit).
  std::function<void(const std::string&)> progress;
};

struct CameraFitReport {
  std::size_t training = 0; // samples the fit used
  std::vector<fit::OutputFit> outputs;
  fit::SparseReport sparse; // when options.flop_budget > 0
};

// Refits x, y, dx, dy, T and weight (and z) of camera.system in place (the aperture outputs keep
// their Taylor terms unless options.apertures); accuracy.method becomes "lsq" or "minimax". Throws fit::FitError when too few samples are solved
// or the budget cannot hold the camera's linear terms, std::invalid_argument on a sparse degree
// outside 1..poly::kMaxDegree.
CameraFitReport fit_camera(CameraPolynomial& camera, const CameraFitOptions& options = {});

} // namespace polyc::camera
