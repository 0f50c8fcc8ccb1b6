// Caustics of a collimated beam through a lens (paper Fig. 1) and the beam's side view (Fig. 8):
// the image path's polynomial over the beam's entrance point, x(x0, y0) on a plane behind the
// lens, with its Jacobian ∂(x, y)/∂(x0, y0) (codegen::with_derivatives) giving every ray the
// footprint of its neighbourhood — the Gaussian filter it is splatted with. The exact tracer
// (Jacobian by central differences) is the reference for the same samples.
#pragma once
#include "compiler/paths/light_paths.h"
#include "compiler/poly/poly_system.h"
#include "frontend/lens_system.h"

#include <array>
#include <memory>
#include <vector>

namespace polyc::camera {

struct BeamOptions {
  int degree = 3;            // 1..13; the paper's Figure 1 uses 3
  double radius_mm = 0.0;    // beam radius at the first vertex plane (0: the first surface's semi-aperture)
  double dx = 0.0, dy = 0.0; // the beam's direction cosines (0, 0: along the axis)
  double lambda_nm = 587.56;
  double plane_mm = 0.0; // the polynomial's plane: this far behind the lens's sensor plane (> 0: further)
  int zoom = 0;
};

// One ray of the beam at a plane: position, direction, T and the derivatives by the entrance
// point; `passed` is false when a clear semi-aperture (the stop included) blocks it or the tracer
// cannot follow it.
struct BeamHit {
  double x = 0, y = 0, dx = 0, dy = 0, transmittance = 0;
  double position_jacobian[2][2] = {};  // ∂(x, y)/∂(x0, y0)
  double direction_jacobian[2][2] = {}; // ∂(dx, dy)/∂(x0, y0)
  bool passed = false;
};

struct Beam {
  BeamOptions options;
  std::shared_ptr<const LensSystem> lens; // own copy (the path points into its dispersions)
  paths::LightPath path;                  // image path to the polynomial's plane
  double plane_z_mm = 0.0;                // that plane's distance behind the last vertex
  // Inputs x, y (mm at the first vertex plane); outputs x, y, dx, dy, T, then one
  // (x² + y²)/r² per clear semi-aperture, then d(o)/d(i) for o in x, y, dx, dy, i in x, y.
  poly::PolySystem system;
  std::size_t first_aperture = 5, first_derivative = 0;
};

// Throws std::invalid_argument when the beam cannot be expanded (direction, radius, degree).
Beam build_beam(const LensSystem& lens, const BeamOptions& options);

// The polynomial (interpreted in double) and the exact tracer at one entrance point; the exact
// Jacobian by central differences of step `step_mm` (and its direction derivatives alike).
BeamHit beam_polynomial(const Beam& beam, double x0, double y0);
BeamHit beam_exact(const Beam& beam, double x0, double y0, double step_mm = 1e-4);

// The same ray `dz_mm` further on in the medium behind the lens (straight flight), with its
// Jacobian carried along: ∂x'/∂x0 = ∂x/∂x0 + dz ∂(dx/dz)/∂x0.
BeamHit propagate(const BeamHit& hit, double dz_mm);

// Flux per pixel, pixel (i, j) covering [x_min + i·pitch_x, x_min + (i+1)·pitch_x) and alike in
// y; W when the beam carries 1 W. (The side view's axes are z and x.)
struct FluxImage {
  int width = 0, height = 0;
  double x_min = 0, y_min = 0, pitch_x = 0.01, pitch_y = 0.01;
  std::vector<double> flux; // row-major, row j = y
  FluxImage() = default;
  FluxImage(int w, int h, double x0, double y0, double px, double py)
      : width(w), height(h), x_min(x0), y_min(y0), pitch_x(px), pitch_y(py),
        flux(std::size_t(w) * std::size_t(h), 0.0) {}
  double& at(int i, int j) { return flux[std::size_t(j) * std::size_t(width) + std::size_t(i)]; }
  double at(int i, int j) const { return flux[std::size_t(j) * std::size_t(width) + std::size_t(i)]; }
  double total() const;
};

enum class BeamEvaluator { Polynomial, Exact };

struct SplatOptions {
  int rays_across = 512;       // stratified grid of that many cells across the beam diameter
  unsigned seed = 1;           // jitter within each cell (0: the cell centres)
  bool jacobian_filter = true; // false: each ray into its pixel (the noisy reference)
  double filter_scale = 2.0;   // the footprint's standard deviation over the mapped cell's (1: ripples between rays)
  double min_sigma_px = 0.5;   // the narrowest footprint (where the Jacobian is singular: the caustic)
  int max_radius_px = 64;      // footprints are cut at 3 sigma and at this half size
};

struct SplatReport {
  std::size_t rays = 0, passed = 0, clipped = 0; // clipped: footprints cut at max_radius_px
  double beam_flux = 1.0;                        // W, the beam's total over its disk
  double transmitted = 0.0;                      // Σ flux × T of the rays that pass (what reaches the plane)
  double splatted = 0.0;                         // what landed inside the image
};

// Splats the beam (1 W over its disk) onto the plane `plane_shift_mm` behind the polynomial's;
// each ray deposits its flux × T exactly (its footprint normalized over its pixels).
SplatReport splat_beam(const Beam& beam, BeamEvaluator evaluator, double plane_shift_mm, FluxImage& image,
                       const SplatOptions& options = {});

// The beam's waist: the plane of least rms radius about the centroid, in closed form from the
// rays' positions and slopes (flux × T weighted), over the stratified beam.
struct BeamWaist {
  double z_mm = 0.0;   // behind the last vertex
  double rms_mm = 0.0; // the rms radius there
  std::size_t rays = 0;
};
BeamWaist beam_waist(const Beam& beam, BeamEvaluator evaluator, int rays_across = 200);

// Where a single exact ray at height h (x0 = h, y0 = 0) crosses the axis behind the last vertex:
// h → 0 is the paraxial focus, h = the beam radius the marginal focus (an axial beam).
double axis_crossing_mm(const Beam& beam, double height_mm);

// The side view (Fig. 8): the meridional fan (y0 = 0) of `rays` rays, flux per pixel of a
// (z, x) image: columns z ∈ [z_min, z_max) behind the last vertex, rows x ∈ [−x_half, x_half);
// each ray spread in x by its footprint |∂x/∂x0| × spacing at that z.
FluxImage side_view(const Beam& beam, BeamEvaluator evaluator, double z_min_mm, double z_max_mm, double x_half_mm,
                    int width, int height, int rays = 4000);

} // namespace polyc::camera
