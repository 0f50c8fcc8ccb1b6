// The renderer's view of a compiled lens: a set of light paths (ghosts, the image path) that map
// batches of entrance rays to sensor positions, stop passes and transmittance. Implementations:
// interpreted PolySystems, JIT kernels, exact tracing (--reference).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

namespace polyc::flare {

constexpr int kMaxStopPasses = 3; // a two-bounce ghost meets the stop once or three times
// Validity margins a path may report (its aperture<K>_<n> / radicand<K>_<n> outputs, polyflare
// --clip-surfaces): the rasterizer clips each like the iris.
constexpr int kMaxMargins = 48;

struct PathInfo {
  std::string name; // "image", "ghost_3_7"
  // Ghost "ghost_I_J": it reflects first at surface J, then at I < J (lens-file numbers, 1-based);
  // -1 for the image path.
  int ghost_i = -1, ghost_j = -1;
  int stop_passes = 0;          // recorded stop positions per ray
  bool uses_wavelength = false; // false: the path was built at one wavelength; lambda is ignored
  // True: the path's transmittance leaves out its two reflectances and it reports the cosines of
  // incidence at them (PathOutputs::reflection_cos; outputs T_refract, cos_r1, cos_r2). The
  // renderer refuses such a path: an evaluator that multiplies them in (polyflare's
  // ReflectanceEvaluator, from the coatings) must wrap it.
  bool split_reflectance = false;
  // Validity margins per ray (PathOutputs::margin), where the series put light along paths the
  // exact ray cannot take: at surfaces where it passes outside a semi-aperture or totally
  // internally reflects.
  int margins = 0;
};

// Where entrance rays are sampled: a disc in the entrance plane (mm), usually the region the
// path's polynomial was expanded over (its x, y normalization).
struct EntranceDisc {
  double center_x = 0.0, center_y = 0.0, radius = 1.0;
};

// Structure-of-arrays batch of entrance rays: position in the entrance plane (mm), direction
// components (dx, dy of the unit vector) and wavelength (nm).
struct RayBatch {
  std::size_t count = 0;
  const float* x = nullptr;
  const float* y = nullptr;
  const float* dx = nullptr;
  const float* dy = nullptr;
  const float* lambda_nm = nullptr;
};

// Per-ray results, written by the evaluator (arrays of at least `count`). stop_x/y[k] for
// k < stop_passes; valid = 0 marks a ray the path cannot carry (exact tracer: missed surface,
// total internal reflection; polynomials: a non-finite value).
struct PathOutputs {
  float* sensor_x = nullptr;
  float* sensor_y = nullptr;
  float* transmittance = nullptr;
  float* stop_x[kMaxStopPasses] = {};
  float* stop_y[kMaxStopPasses] = {};
  std::uint8_t* valid = nullptr;
  float* reflection_cos[2] = {}; // split_reflectance paths: cos of incidence at the 1st, 2nd reflection
  // k < PathInfo::margins (where not null): >= 0 the ray survives that test, < 0 it is lost there
  // (1 − (x² + y²)/r² of a semi-aperture, the refraction radicand of a TIR test).
  float* margin[kMaxMargins] = {};
};

class PathEvaluator {
public:
  virtual ~PathEvaluator() = default;
  virtual std::size_t path_count() const = 0;
  virtual const PathInfo& path(std::size_t index) const = 0;
  virtual EntranceDisc entrance(std::size_t index) const = 0;
  // Must be safe to call from several threads at once (different batches).
  virtual void evaluate(std::size_t index, const RayBatch& rays, const PathOutputs& out) const = 0;
  virtual std::string describe() const = 0; // "interpreted polynomials, degree 3", ...
  // How path `index` meets the renderer's batches, one block of text (polyflare
  // --print-after=binding); evaluators with a name binding print it.
  virtual std::string describe_path(std::size_t index) const {
    const PathInfo& p = path(index);
    return "path " + p.name + ": " + std::to_string(p.stop_passes) + " stop passes, " +
           (p.uses_wavelength ? "wavelength from the rays" : "one wavelength") + "\n";
  }
};

} // namespace polyc::flare
