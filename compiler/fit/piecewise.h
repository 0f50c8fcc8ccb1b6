// Piecewise polynomials: the domain cut into rings of the normalized pupil (or field) radius,
// each ring its own PolySystem fitted on its rays. Rings keep every piece mirror symmetric, so
// each piece has the same monomials as the whole — a ray costs one piece's FLOPs plus the ring
// test (ρ² = u_x² + u_y², compared with the boundaries).
#pragma once
#include "compiler/fit/accuracy.h"
#include "compiler/fit/fit.h"

#include <string>
#include <vector>

namespace polyc::fit {

enum class SplitBy {
  Pupil, // rings of the normalized entrance position (inputs "x", "y")
  Field, // rings of the normalized direction (inputs "dx", "dy")
};

struct PiecewiseSystem {
  SplitBy split = SplitBy::Pupil;
  int u_input = 0, v_input = 1; // the two inputs whose normalized radius selects the piece
  std::vector<double> breaks;   // ascending ring boundaries in ρ (pieces.size() − 1 of them)
  std::vector<poly::PolySystem> pieces;

  std::size_t piece_of(const double* physical) const;
  void evaluate(const double* physical, double* out) const;
};

struct PiecewiseOptions {
  int pieces = 2;
  SplitBy split = SplitBy::Pupil;
  // Each piece also trains on the rays this far (in ρ) beyond its boundaries, so that neighbours
  // agree across a boundary instead of each overshooting at its own edge.
  double overlap = 0.03;
};

struct PiecewiseFit {
  PiecewiseSystem system;
  std::vector<FitResult> pieces;
  std::vector<ExchangeReport> exchanges;
};

// Boundaries at quantiles of ρ over the training rays (equal ray counts per piece); each piece
// fitted by fit_exchange on its rays (and its pool rays, when a pool is given).
PiecewiseFit fit_piecewise(const poly::PolySystem& model, const SampleSet& training, const SampleSet& pool,
                           const FitOptions& options, const PiecewiseOptions& piecewise,
                           const ExchangeOptions& exchange = {});

Accuracy measure(const PiecewiseSystem& system, const SampleSet& samples);

// Continuity at the ring boundaries: for each boundary, the largest jump of the sensor position
// |(Δx, Δy)| between the two pieces that meet there, both evaluated at each sample whose ρ lies
// within `band` of the boundary (the jump a ray sees when it crosses it), in mm.
struct BoundaryJump {
  double rho = 0;      // the boundary
  double max_jump = 0; // mm
  std::size_t samples = 0;
};
std::vector<BoundaryJump> boundary_jumps(const PiecewiseSystem& system, const SampleSet& samples, double band = 0.01);

// FLOPs per ray: the most expensive piece, plus the ring test.
std::size_t piecewise_flops(const PiecewiseSystem& system);

} // namespace polyc::fit
