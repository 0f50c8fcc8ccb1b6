// Rasterized ghosts: per path and wavelength a regular grid of entrance rays over the path's
// sampling rectangle (the pilot's). Each grid cell, split into two triangles, is mapped by the
// polynomial's values at its vertices (affinely within the triangle) to the stop plane at every
// pass and to the film. The triangle is clipped in its own parameter space by the entrance disc
// and the iris polygon at every stop pass (exact for the piecewise-linear map, so aperture
// shapes keep sharp edges at any grid size); what remains carries the flux
// ∫ T · irradiance dA of its entrance area and is drawn on the film with exact area coverage
// (CoverageFilm), spread over its film area. Folded triangles (a caustic inside the cell) add
// with their absolute area; cells large on the film or folded are subdivided (new rays).
// Nothing is random: two renders are identical, whatever the seed or thread count. Over the
// cell budget each path's grid is sized by its share of the light (raster_budget.h).
#pragma once
#include "runtime/flare/renderer.h"

namespace polyc::flare {

class WorkerPool;

// Renders `survey`'s paths (their sampling rectangles from FlareRenderer::survey).
RenderResult render_raster(const PathEvaluator& lens, const RenderSettings& settings, WorkerPool& pool,
                           std::vector<PathStats> survey, const Light& light);

} // namespace polyc::flare
