// Fits whose position inputs live on the aperture stop (`--fit-plane stop`): a fit-only
// parameterization. No Taylor expansion exists there (the paths stage expands at the entrance
// pupil or the first vertex), but a fit needs only rays: they are drawn at the entrance plane as
// usual and relabelled by their exact stop position, so the domain is the same set of plausible
// rays. For a fisheye, whose entrance pupil moves and tilts with the field, the stop is where a
// ray bundle stays put.
#pragma once
#include "compiler/fit/samples.h"
#include "compiler/poly/poly_system.h"

namespace polyc::fit {

// Inputs (stop_x, stop_y, then the samples' other inputs) from the rays' first stop pass
// (outputs stop1_x, stop1_y, which must be present: FitError otherwise); outputs unchanged.
SampleSet at_stop_plane(const SampleSet& samples);

// The model of a stop-plane fit: `entrance`'s inputs with x, y replaced by stop_x, stop_y
// (scaled by the stop's semi-aperture), its outputs without terms (the fit's basis is then the
// mirror-symmetric one to the degree).
poly::PolySystem stop_plane_model(const poly::PolySystem& entrance, double stop_radius);

} // namespace polyc::fit
