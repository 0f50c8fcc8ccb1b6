// Where a path's input variables live and how they are normalized: the entrance pupil (default)
// or the first vertex plane, the physical range of each input (pupil radius, field direction,
// wavelength band, zoom) and the list of PolySystem input Variables the scene needs.
#pragma once

#include "compiler/optics/expansion.h"
#include "compiler/poly/poly_system.h"
#include "frontend/lens_system.h"

#include <string>
#include <vector>

namespace polyc::paths {

struct EntrancePlane {
  std::string parameterization = "pupil"; // "pupil" | "vertex"
  double z = 0;                           // mm from the first vertex (+z towards the sensor)
  double radius_x = 1, radius_y = 1;      // pupil (or first clear) semi-aperture, mm
  double max_dx = 0.1, max_dy = 0.1;      // field: largest direction component of the light
  // The direction inputs (Scene::field_map): the cosines, or field coordinates over the same field
  // (the box |dx| <= max_dx, |dy| <= max_dy stays the domain, whatever the coordinates).
  optics::FieldMap field_map = optics::FieldMap::Cosines;
  // Paraxial entrance pupil position per meridian (they differ for anamorphic front groups;
  // the plane used is their mean).
  double pupil_z_x = 0, pupil_z_y = 0;
  std::vector<std::string> notes; // why a fallback was taken, for the report
};

// The paraxial entrance pupil (the stop imaged through the elements in front of it) from a
// y-nu trace at the scene's wavelength (λ centre when it varies) and zoom (mid position when it
// varies), and the field from the sensor half-size over the focal length in each meridian.
EntrancePlane entrance_plane(const LensSystem& lens, const Scene& scene);

// The scale of the field coordinates over the field: the largest |a|, |b| over the box (or the
// disc through its corners) of direction cosines, max_d · g(θ)/sin θ at the corner's θ (≤ 90°).
double field_coordinate_scale(const EntrancePlane& plane, double max_d);

// The expansion variables of the paths stage as the construction kit's ExpansionSpace (the one
// variable layout, optics/expansion.h): about the axis at the entrance plane, scaled by the
// pupil radii and the field; λ over the band when the scene varies it (centre_wavelength
// otherwise); zoom t ∈ [0, 1] (offset 0.5, scale 0.5) when it varies, else 0 (a fixed zoom is
// in the path's distances).
optics::ExpansionSpace expansion_space(const EntrancePlane& plane, const Scene& scene, int degree = 3);

// Index of each variable inside the PolySystem inputs (-1 when the scene keeps it fixed): the
// order of ExpansionSpace (x, y, dx, dy, then λ and zoom when they vary).
struct VariableLayout {
  int x = 0, y = 1, dx = 2, dy = 3, lambda = -1, zoom = -1;
  int count = 4;
};
VariableLayout variable_layout(const Scene& scene);

// The PolySystem inputs, expansion_space(plane, scene).inputs(): physical value p = offset +
// scale u with u ∈ [-1, 1] over the range. x, y: position on the entrance plane (mm); dx, dy:
// direction components of the incoming light (or its field coordinates, plane.field_map); lambda: nm over the band; zoom: t ∈ [0, 1].
std::vector<poly::Variable> input_variables(const EntrancePlane& plane, const Scene& scene);

// The wavelength and zoom t at which the expansion is centred.
double centre_wavelength(const Scene& scene);

} // namespace polyc::paths
