// The planar scene in front of the lens: a picture or a target of a physical size on a plane at
// a distance from the first vertex, optionally tilted (depth of field across the frame), and
// where the camera's rays meet it.
#pragma once
#include "tools/lens_image/picture.h"
#include "tools/lens_image/rgb_spectrum.h"
#include "tools/lens_image/target.h"

#include "frontend/lens_system.h"

#include <array>
#include <optional>

namespace polyc::lens_image {

struct PlaneGeometry {
  double distance_mm = 2000; // first vertex → the plane's centre on the axis
  double tilt_deg = 0;       // about the x axis; > 0 turns the picture's top away from the lens
  double width_mm = 1000, height_mm = 667;
};

// Picture coordinates of the point where a camera ray meets the plane.
struct PlaneHit {
  double s = 0, t = 0; // 0..1 across (left to right in the output) and down; outside: off the picture
  bool on_picture() const { return s >= 0 && s < 1 && t >= 0 && t < 1; }
};

// The ray at the first vertex plane (x, y mm), direction (dx, dy) with dz < 0 (towards the
// scene): where it meets the plane, or nullopt when it runs parallel or away from it. The
// picture is placed so that an ideal lens, which inverts, shows it upright in the film's pixel
// order (docs/camera.md, "Images through a lens"): its left edge at +x, its top at +y.
std::optional<PlaneHit> intersect(const PlaneGeometry& plane, double x, double y, double dx, double dy);

// How far in front of the first vertex (mm, >= 0) any surface of the lens reaches within its
// clear semi-aperture at `zoom`: a scene plane must lie beyond it.
double lens_front_reach(const LensSystem& lens, int zoom);

// Throws std::invalid_argument when the plane is not a valid scene for this lens: distance not
// positive or finite, inside the lens (the plane within the lens's front reach anywhere inside
// its largest semi-aperture), a tilt of 80° or more, a size that is not positive.
void check_plane(const PlaneGeometry& plane, const LensSystem& lens, int zoom);

// What is on the plane: a picture (RGB, upsampled to reflectance spectra) or a grey target.
class SceneContent {
public:
  SceneContent(Target target) : target_(target) {}
  SceneContent(Picture picture, const RgbUpsampling& upsampling);

  // Height over width of the content's own shape (pictures: rows / columns; targets: nullopt,
  // they take the frame's).
  std::optional<double> aspect() const;
  // Spectral radiance at (s, t) (inside [0, 1)² unless unbounded) and nm, for a plane of
  // `aspect` = height / width.
  double radiance(const PlaneHit& hit, double nm, double aspect) const;
  std::string describe() const;
  // Whether the content covers the whole plane (white, checkerboard: a tilted plane fills the
  // frame) rather than the picture's rectangle only.
  bool unbounded() const;

private:
  std::optional<Target> target_;
  flare::Image mix_; // per pixel: the band mix of its RGB
};

} // namespace polyc::lens_image
