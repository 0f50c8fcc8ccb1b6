// The exact inverse of the camera: for a sensor point and a stop point, the sensor-side
// direction whose exact ray meets the stop there, by safeguarded Newton on the exact tracer with
// the Jacobian from the same templated optics run on a first-order Tps.
#pragma once
#include "compiler/camera/camera.h"

namespace polyc::camera {

struct ExactInverseOptions {
  double tolerance_mm = 1e-10; // |stop position − target| at convergence
  int max_iterations = 60;
  int max_halvings = 40; // line-search halvings per iteration
};

// The sensor-side direction (dx, dy) of the camera ray (dz < 0) and the stop position it gives,
// with ∂stop/∂direction: one exact trace of the camera path up to the stop on a Tps of degree 1.
struct StopMap {
  optics::TraceStatus status;
  double x = 0, y = 0;        // stop position, mm
  double jacobian[2][2] = {}; // ∂(x, y)/∂(dx, dy)
};
StopMap stop_map(const CameraGeometry& g, double x_sensor, double y_sensor, double dx, double dy, double lambda_nm,
                 double focus_offset = 0.0);

// Newton from `start` (the sensor-side direction, e.g. the polynomial's) to the exact solution;
// then the whole camera path traced exactly: the ray, T, vignetting and the exact weight
// π T r² / |det ∂stop/∂direction|.
CameraRay exact_inverse(const CameraGeometry& g, const CameraSample& sample, const double start[2],
                        const ExactInverseOptions& options = {});

// Every sample, each started from the polynomial's sensor direction.
void evaluate_exact(const CameraPolynomial& camera, std::span<const CameraSample> samples, std::span<CameraRay> rays,
                    const ExactInverseOptions& options = {});

} // namespace polyc::camera
