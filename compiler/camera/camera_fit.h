// Domain-fitted camera polynomials: the Taylor camera's monomials refitted (compiler/fit, least
// squares or minimax) to the exact inverse over the whole sensor × aperture disk, so the error is
// spread over the domain instead of growing away from the axis.
#pragma once
#include "compiler/camera/camera.h"
#include "compiler/fit/fit.h"

namespace polyc::camera {

struct CameraFitOptions {
  fit::Norm norm = fit::Norm::Minimax;
  int samples = 0;   // training samples (sensor × aperture, exact status ok); 0: 4 per coefficient
  unsigned seed = 2; // of the training samples (measure_accuracy uses seed 1)
  // Also refit the aperture outputs, to the exact (x² + y²)/r² of the solved rays that are ok or
  // vignetted (the vignetting edge is in that domain); false: they keep their Taylor terms.
  bool apertures = false;
};

struct CameraFitReport {
  std::size_t training = 0; // samples the fit used
  std::vector<fit::OutputFit> outputs;
};

// Refits x, y, dx, dy, T and weight (and z) of camera.system in place (the aperture outputs keep
// their Taylor terms unless options.apertures); accuracy.method becomes "lsq" or "minimax". Throws fit::FitError when too few
// samples are solved.
CameraFitReport fit_camera(CameraPolynomial& camera, const CameraFitOptions& options = {});

} // namespace polyc::camera
