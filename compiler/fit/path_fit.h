// Fitting one light path end to end: training and test rays from the exact tracer over the
// path's plausible domain, the fit of its Taylor system's basis (fit.h), and the measured error
// of both the Taylor and the fitted polynomial on the test rays — the accuracy reported per
// compiled path.
#pragma once
#include "compiler/fit/accuracy.h"
#include "compiler/fit/fit.h"
#include "compiler/fit/path_sampling.h"
#include "compiler/fit/select.h"

#include <string>

namespace polyc::fit {

struct PathFitOptions {
  FitOptions fit;
  DomainOptions domain;
  std::size_t training = 100000, test = 100000; // rays that pass, each set
  std::uint64_t seed = 1;                       // training, test and pool use separate streams of it
  // Minimax: a pool of further rays for the exchange (fit_exchange); 0 fits the training rays only.
  std::size_t pool = 0;
  ExchangeOptions exchange;
  // sparse.flop_budget > 0: the terms are selected to that many FLOPs per ray from the
  // symmetric basis to sparse.degree (select.h), then refitted in fit.norm on those terms.
  SparseOptions sparse;
  bool measure_taylor = true; // also measure the Taylor system on the test rays
  // Fit at the stop plane (stop_plane.h): inputs stop_x, stop_y in place of x, y, the symmetric
  // basis to fit.degree (default: the Taylor system's), stop1_x, stop1_y the identity. The test
  // rays are the same rays, relabelled; the Taylor system is measured at the entrance plane.
  bool stop_plane = false;
};

struct PathFit {
  FitResult fit;           // fit.system: the fitted PolySystem
  Accuracy taylor, fitted; // on the test rays (taylor: when measured)
  SamplingStats training_stats, test_stats, pool_stats;
  ExchangeReport exchange;
  SparseReport sparse; // when selected
  double sample_seconds = 0, fit_seconds = 0;
};

PathFit fit_path(const paths::LightPath& path, const paths::ExpansionSetup& setup, const poly::PolySystem& taylor,
                 const PathFitOptions& options);

// Test rays alone (the stream fit_path tests on), to measure any system of the path.
SampleSet test_rays(const paths::LightPath& path, const paths::ExpansionSetup& setup, const PathFitOptions& options,
                    SamplingStats* stats = nullptr);

// "lsq" | "minimax" ↔ Norm; throws std::invalid_argument naming the valid values.
Norm parse_norm(const std::string& name);
const char* norm_name(Norm norm);

} // namespace polyc::fit
