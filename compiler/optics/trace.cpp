// The exact tracer: the generic transfer with S = double plus the semi-aperture bookkeeping.
#include "compiler/optics/trace.h"

#include "compiler/optics/transfer.h"

#include <limits>

namespace polyc::optics {

std::string to_string(const TraceStatus& s) {
  const std::string k = std::to_string(s.surface + 1);
  switch (s.status) {
  case RayStatus::Ok: return "ok";
  case RayStatus::Vignetted: return "vignetted:" + k;
  case RayStatus::Missed: return "missed:" + k;
  case RayStatus::TotalInternalReflection: return "tir:" + k;
  case RayStatus::BadInput: return "bad-input";
  case RayStatus::Backwards: return "backward:" + k;
  }
  return "unknown";
}

std::string describe(const TraceStatus& s) {
  const std::string k = std::to_string(s.surface + 1);
  switch (s.status) {
  case RayStatus::Ok: return "ok";
  case RayStatus::Vignetted: return "vignetted at surface " + k;
  case RayStatus::Missed: return "misses surface " + k;
  case RayStatus::TotalInternalReflection: return "total internal reflection at surface " + k;
  case RayStatus::BadInput: return "bad input ray (needs finite values and dx² + dy² < 1)";
  case RayStatus::Backwards: return "turns against the path's direction at surface " + k;
  }
  return "unknown";
}

TraceResult trace(const Path& path, const Ray<double>& in, double lambda_nm, double zoom) {
  TraceResult result;
  result.ray = in;
  TraceStatus vignetted;
  auto observer = [&](const Event& e, std::size_t i, const Ray<double>& ray, const InterfaceHit<double>* hit) {
    if (e.kind == EventKind::Record) result.records.push_back({e.label, e.surface, ray});
    if (vignetted.ok() && outside_semi_aperture(path, i, ray, hit))
      vignetted = {RayStatus::Vignetted, e.surface, int(i)};
  };
  const TraceStatus fatal = transfer(path, result.ray, lambda_nm, zoom, observer);
  if (!fatal.ok()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    result.ray = {nan, nan, nan, nan, in.direction};
    result.status = fatal;
  } else {
    result.status = vignetted;
  }
  return result;
}

} // namespace polyc::optics
