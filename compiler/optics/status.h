// The fate of one ray through a path, as the exact tracer reports it (and the reason a series
// expansion cannot be built when its expansion point fails).
#pragma once
#include <string>

namespace polyc::optics {

enum class RayStatus {
  Ok,
  Vignetted,               // passed outside a semi-aperture (still traced to the end)
  Missed,                  // no first forward intersection with a surface within its domain
  TotalInternalReflection, // no refracted ray
  BadInput,                // dx² + dy² ≥ 1 or a non-finite input
  Backwards,               // after a surface the ray runs against the direction the path expects there
};

struct TraceStatus {
  RayStatus status = RayStatus::Ok;
  int surface = -1; // Event::surface of the event concerned (-1: none)
  int event = -1;   // index into Path::events (-1: none)
  bool ok() const { return status == RayStatus::Ok; }
};

// "ok", "vignetted:K", "missed:K", "tir:K", "backward:K", "bad-input"; the CSV status column. K is the surface
// number as users see it: 1-based, front to back, the stop included (Event::surface + 1).
std::string to_string(const TraceStatus& s);
// Human-readable, for error messages: "misses surface 3" (1-based as well).
std::string describe(const TraceStatus& s);

} // namespace polyc::optics
