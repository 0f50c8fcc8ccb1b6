// Which light paths a scene needs: the image path and every two-bounce ghost path of a
// LensSystem, as optics::Path event lists (propagate / refract / reflect / record).
#pragma once

#include "compiler/optics/path.h"
#include "frontend/lens_system.h"

#include <optional>
#include <string>
#include <vector>

namespace polyc::paths {

// Surfaces are numbered in user-facing text (path names, --path ghost:I,J) as in the lens
// file: 1..N front to back, the stop included. Event::surface holds the 0-based index.
//
// A ghost reflects first at surface J, travels back, reflects at I < J and goes on to the
// sensor. A surface with the same medium (dispersion) on both sides reflects nothing (T = 0 for
// every ghost at it): a pure aperture stop (flat, one medium), a dummy surface of an imported
// file, a curved stop in air. It is still passed (the stop recorded, 1 or 3 times) but is no
// reflector. A lens with M reflecting surfaces has M(M-1)/2 ghosts: 820 for the 42-line Canon
// anamorphic, whose 42 lines include the iris (the paper's 861 = 42·41/2 counts the iris as well).
bool can_reflect(const LensSystem& lens, int surface);
// Why surface `surface` (0-based) is no reflector, for messages and the paths report ("the aperture
// stop, with air on both sides"); empty when it reflects.
std::string why_not_reflecting(const LensSystem& lens, int surface);
int reflecting_surface_count(const LensSystem& lens);
int ghost_count(const LensSystem& lens); // M(M-1)/2

// Zoom thickness as a quadratic in t ∈ [0, 1] through the zoom positions (placed at
// t = p/(P-1)); least squares when there are more than three, exact for up to three.
struct ZoomQuadratic {
  double c0 = 0, c1 = 0, c2 = 0;
  double max_residual = 0; // mm, at the zoom positions
};
ZoomQuadratic zoom_quadratic(const Surface& surface, int zoom_count);

// Where a path starts: the ray enters in the object medium at plane `z` (mm, relative to the
// first vertex; the entrance pupil lies usually behind it, z > 0).
struct PathOptions {
  double entrance_z = 0;
  bool vary_zoom = false; // thickness events carry the zoom quadratic
  int zoom = 0;           // the fixed position otherwise
};

// A path with what the optics Event does not carry: for a Reflect event the medium beyond the
// surface (the reflectance needs both indices), parallel to path.events (nullptr elsewhere).
struct LightPath {
  optics::Path path;
  bool ghost = false;
  int first = -1, second = -1; // 0-based surfaces of the first (J) and second (I) reflection
  std::vector<const Dispersion*> beyond;
  int stop_passes = 0;
};

LightPath image_path(const LensSystem& lens, const PathOptions& options);
// first_reflection = J, second_reflection = I (0-based), I < J, both can_reflect.
LightPath ghost_path(const LensSystem& lens, int second_reflection, int first_reflection, const PathOptions& options);

// All paths the scene asks for: the image path first, then ghosts ordered by J then I.
std::vector<LightPath> enumerate_paths(const LensSystem& lens, const Scene& scene, const PathOptions& options);

// The camera path: the image path traversed from the sensor plane towards the scene (every
// Propagate distance negative, refractions in reverse, the stop recorded once as stop1), ending
// with a Record labelled kFrontLabel at the first vertex plane. Its rays start at the sensor with
// direction −1 (dz < 0); by reciprocity its Fresnel product equals the image path's.
inline const std::string kFrontLabel = "front";
LightPath camera_path(const LensSystem& lens, const PathOptions& options);

// The pieces that paths have in common, for the shared expansion (expand.h). Ghost (I, J) is
//   image[0, vertex[J]) + chain[J][0, arrive[J][I]) + turn[I] + image[leave[I], end)
// event for event (tests check this against ghost_path).
struct SharedSegments {
  LightPath image;
  std::vector<std::size_t> vertex; // [k]: first image event at vertex k (its pass); [N]: sensor record
  std::vector<std::size_t> leave;  // [k]: the image event that leaves vertex k (propagate k -> k+1)
  std::vector<LightPath> chain;    // [J]: reflect at J, then back towards the object (empty if J cannot reflect)
  std::vector<std::vector<std::size_t>> arrive; // [J][k]: chain[J] index on arriving at vertex k < J
  std::vector<LightPath> turn;                  // [I]: the second reflection at I (travelling backwards)
};
SharedSegments shared_segments(const LensSystem& lens, const PathOptions& options);

// "image", "ghost_I_J" (1-based); and the parser of the --path argument ("image",
// "ghost:I,J" or "ghost_I_J"). Returns the 0-based (I, J), or nullopt for the image path;
// throws std::invalid_argument with a message naming the valid range.
std::string ghost_name(int second_reflection, int first_reflection);
struct PathSelector {
  bool ghost = false;
  int second = -1, first = -1; // 0-based I < J
};
PathSelector parse_path_selector(const std::string& text, const LensSystem& lens);

// The path a system is named after ("image", "ghost_I_J"); throws std::invalid_argument naming a
// name that is no path of the lens.
LightPath path_named(const LensSystem& lens, const std::string& name, const PathOptions& options);

// The text dump of `polyc emit --emit=paths`: one path per block, one event per line.
std::string describe(const LightPath& path, const LensSystem& lens);

} // namespace polyc::paths
