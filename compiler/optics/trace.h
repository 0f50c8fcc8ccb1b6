// The exact sequential ray tracer (the transfer templates with S = double): one ray through one
// path, with a status per ray — ok, vignetted at k, missed k, TIR at k, backward at k, bad input — and never a
// silent NaN.
#pragma once
#include "compiler/optics/path.h"
#include "compiler/optics/ray.h"
#include "compiler/optics/status.h"

#include <string>
#include <vector>

namespace polyc::optics {

struct RecordedRay {
  std::string label; // Event::label of the Record event
  int surface = -1;
  Ray<double> ray;
};

struct TraceResult {
  // The ray at the end of the path. When the ray cannot continue (missed, TIR, bad input) its
  // components are NaN and `status` says why; a vignetted ray is traced to the end.
  Ray<double> ray;
  TraceStatus status;
  std::vector<RecordedRay> records; // one per Record event reached, in path order
};

// Trace `in` (given at the path's first plane) at wavelength lambda_nm and zoom parameter t ∈ [0,1].
// Vignetting: an interface hit with x² + y² > semi_aperture², or a Record event of a stop that is
// a pure aperture (a plane in one medium) whose ray lies outside the event's semi_aperture (a stop
// that is itself a surface is tested at its interface's hit); 0 means unlimited. The first such
// surface is reported.
TraceResult trace(const Path& path, const Ray<double>& in, double lambda_nm, double zoom = 0.0);

} // namespace polyc::optics
