// The safeguarded Newton solve behind an exact inverse, for any path and start plane: the
// direction (dx, dy) of a ray from a given point whose exact trace meets the stop at a target
// point. Bounded steps, a backtracking line search on the stop-position residual that backs away
// from rays the tracer cannot follow (missed, TIR, backward); the Jacobian from the same optics
// run on a first-order Tps. The camera's exact inverse (exact_inverse.h, from the sensor) and the
// light tracer (light_trace.h, from the scene) both solve with it.
#pragma once
#include "compiler/camera/exact_inverse.h"
#include "compiler/optics/path.h"

namespace polyc::camera {

struct StopSolve {
  bool converged = false;
  double direction[2] = {0.0, 0.0};
  StopMap map; // at the final direction (its Jacobian gives the weight)
  int iterations = 0;
  double residual_mm = 0.0;
  optics::TraceStatus failure; // what stopped the last rejected ray, or the start
};

// Events [0, stop_event] of `path` from (x, y) with direction sign `sign` (+1 towards the sensor).
StopMap stop_map_on(const optics::Path& path, std::size_t stop_event, double x, double y, int sign, double dx,
                    double dy, double lambda_nm, double zoom);

StopSolve solve_stop_direction(const optics::Path& path, std::size_t stop_event, double x, double y, int sign,
                               double target_x, double target_y, double lambda_nm, double zoom, const double start[2],
                               const ExactInverseOptions& options);

} // namespace polyc::camera
