// Command-line options of domain-fitted polynomials (compiler/fit), shared by `polyc fit`,
// `polyc compile --fit` and `polyc stats --fit`, and of measuring the compiled systems' accuracy
// (`--measure`, `--measure-rays` of compile and stats). Header-only.
#pragma once
#include "commands.h"

#include "compiler/fit/path_lens.h"
#include "frontend/load.h"

#include <iostream>
#include <string>

namespace polyc::cli {

struct FitCliOptions {
  std::string norm;         // "": off; "taylor": measure the Taylor systems only; "lsq", "minimax": fit
  std::size_t rays = 20000; // training rays per path; as many test rays; 10× as many pool rays (minimax)
  std::uint64_t seed = 1;
  std::string basis = "pattern";
  int degree = -1; // symmetric basis degree (default: the system's)
  std::size_t terms = 0;
  std::size_t flops = 0;  // > 0: sparse selection to this many FLOPs per ray (compiler/fit/select.h)
  bool progress = false;  // progress lines on stderr (on by default with --fit-flops)
  bool refit_all = false; // exchange rounds refit every output (as before; for comparing the cost)
  std::string field = "box";
  double margin = 1.25;
  int threads = 2;
  std::string paths = "image";    // which paths are fitted (the others are measured): image | all
  std::string plane = "entrance"; // where the fitted polynomial's position inputs live: entrance | stop
};

// `norm_flag`: the name of the option that chooses the norm ("--fit").
inline void add_fit_options(CLI::App& sub, FitCliOptions& o, const std::string& norm_flag = "--fit") {
  auto* g = sub.add_option_group("fitting", "domain-fitted polynomials instead of Taylor (docs/fitting.md)");
  g->add_option(norm_flag, o.norm,
                "fit each path's polynomial to exact traces over its whole plausible domain: lsq (least "
                "squares) or minimax (smallest maximum error); same monomials, so no more FLOPs than Taylor. "
                "taylor: keep Taylor, only measure its error over the domain")
      ->check(CLI::IsMember({"taylor", "lsq", "minimax"}));
  g->add_option("--fit-rays", o.rays, "training rays per path (as many test rays; minimax: 10x as many pool rays)")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t(10), std::size_t(10000000)));
  g->add_option("--fit-seed", o.seed, "seed of the ray samples (fits are deterministic for a seed)")
      ->capture_default_str();
  g->add_option("--fit-basis", o.basis,
                "pattern: the Taylor system's monomials; symmetric: every mirror-symmetric monomial to --fit-degree")
      ->capture_default_str()
      ->check(CLI::IsMember({"pattern", "symmetric"}));
  g->add_option("--fit-degree", o.degree,
                "degree of the symmetric basis (default: the path's; with --fit-flops: of the candidates, default 11)")
      ->check(CLI::Range(1, 15));
  g->add_option("--fit-terms", o.terms,
                "keep at most this many terms per output (backward elimination; with --fit-flops: a cap per output)");
  g->add_option("--fit-flops", o.flops,
                "sparse fit: choose each path's terms from every mirror-symmetric monomial to --fit-degree (default "
                "11) by orthogonal matching pursuit per FLOP, to at most this many FLOPs per ray for the whole "
                "system, then refit them in the norm (docs/fitting.md)")
      ->check(CLI::Range(std::size_t(1), std::size_t(1000000)));
  g->add_flag("--fit-progress", o.progress, "progress lines of long fits on stderr (on with --fit-flops)");
  g->add_flag("--fit-refit-all", o.refit_all,
              "each exchange round refits every output, also those the pool finds within tolerance (slower; the "
              "behaviour before, for comparison)");
  g->add_option("--fit-field", o.field, "direction domain: box (the sensor frame) | disc (through its corners)")
      ->capture_default_str()
      ->check(CLI::IsMember({"box", "disc"}));
  g->add_option("--fit-margin", o.margin,
                "positions are sampled over this multiple of the entrance radius; the semi-apertures decide")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 10.0));
  g->add_option("--fit-paths", o.paths,
                "paths to fit: image, or all (ghosts too: minutes per lens at degree 7); the others are measured "
                "(compile, stats: as --measure says)")
      ->capture_default_str()
      ->check(CLI::IsMember({"image", "all"}));
  g->add_option("--fit-plane", o.plane,
                "position inputs of the fitted polynomial: entrance (the scene's pupil or vertex plane, x, y) | stop "
                "(the aperture stop, inputs stop_x, stop_y: rays drawn at the entrance plane, relabelled by their "
                "exact stop position; symmetric basis to --fit-degree; fisheyes converge far better there)")
      ->capture_default_str()
      ->check(CLI::IsMember({"entrance", "stop"}));
  g->add_option("--fit-threads", o.threads, "threads for tracing and fitting")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
}

inline fit::LensFitOptions lens_fit_options(const FitCliOptions& o) {
  fit::LensFitOptions l;
  l.fit = !o.norm.empty() && o.norm != "taylor";
  if (l.fit) l.path.fit.norm = fit::parse_norm(o.norm);
  l.path.training = o.rays;
  l.path.test = o.rays;
  l.path.pool = l.path.fit.norm == fit::Norm::Minimax ? 10 * o.rays : 0;
  l.path.seed = o.seed;
  l.path.fit.basis = o.basis == "symmetric" ? fit::BasisChoice::Symmetric : fit::BasisChoice::Pattern;
  l.path.fit.degree = o.degree;
  l.path.fit.term_budget = o.terms;
  if (o.flops > 0) { // the sparse selection owns --fit-degree and --fit-terms
    l.path.sparse.flop_budget = o.flops;
    l.path.sparse.degree = o.degree > 0 ? o.degree : 11;
    l.path.sparse.max_terms = o.terms;
    l.path.fit.term_budget = 0;
  }
  if (o.progress || o.flops > 0)
    l.path.fit.progress = [](const std::string& line) { std::cerr << "polyc: " << line << "\n"; };
  l.path.fit.threads = o.threads;
  l.path.domain.field = o.field == "disc" ? fit::FieldShape::Disc : fit::FieldShape::Box;
  l.path.domain.position_margin = o.margin;
  l.path.domain.threads = o.threads;
  l.path.exchange.rounds = 8;
  l.path.exchange.refit_all = o.refit_all;
  l.ghosts = o.paths == "all";
  l.path.stop_plane = o.plane == "stop";
  return l;
}

// Measuring the accuracy every compiled path carries (PolySystem::accuracy → the module's
// polyc_path). Paths that are fitted are measured by their fit; these options cover the others.
struct MeasureCliOptions {
  std::string paths = "auto"; // auto | all | image | none
  // auto: every path of a lens with at most this many (the tessar's 22 cost ~0.4 s), else the
  // image path (the anamorphic's 820 ghosts would take minutes).
  static constexpr std::size_t kAutoAllPaths = 64;
  std::size_t rays = 2000; // test rays per path
  // Candidate rays traced for measuring, the whole compile: auto's default keeps a compile of
  // any lens it measures fully about a second (about 1 us of CPU per candidate of a 10-surface
  // ghost on the loaded development machine, 2 threads; the tessar's 22 paths need 727 040).
  // -1: the default of --measure (auto: kAutoBudget, all and image: unlimited); 0: unlimited.
  static constexpr std::size_t kAutoBudget = 1'000'000;
  long long budget = -1;
  std::size_t budget_for() const {
    if (budget >= 0) return std::size_t(budget);
    return paths == "auto" ? kAutoBudget : 0;
  }
};

// Returns the group, whose count_all() says whether any of its options was given.
inline CLI::Option_group* add_measure_options(CLI::App& sub, MeasureCliOptions& o) {
  auto* g = sub.add_option_group("accuracy", "measured error of each compiled path (module metadata, docs/fitting.md)");
  g->add_option("--measure", o.paths,
                "measure the compiled polynomials against the exact tracer on test rays over each path's "
                "plausible domain: image (the image path; cheap), all (ghosts too: ~0.4 s for the tessar, minutes "
                "for lenses with hundreds of ghosts), auto (all for at most 64 paths, else image, within "
                "--measure-budget), none")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "all", "image", "none"}));
  g->add_option("--measure-rays", o.rays, "test rays per measured path")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t(10), std::size_t(10000000)));
  g->add_option("--measure-budget", o.budget,
                "candidate rays traced for measuring, all paths together (image path first); paths beyond it "
                "stay 'not measured'. Default: 1000000 for auto (about a second), unlimited for all and image; "
                "0: unlimited")
      ->check(CLI::Range(0LL, 1000000000000LL));
  return g;
}

// `fit`: the fit options (also when no fit is asked for: seed, domain, threads); `measure` sets
// which of the paths the fit does not cover are measured, and on how many rays. A path whose
// domain passes fewer than 1 in 200 candidates is left "not measured" rather than sampled for long.
inline fit::LensFitOptions lens_measure_options(const FitCliOptions& fit, const MeasureCliOptions& measure) {
  fit::LensFitOptions l = lens_fit_options(fit);
  if (fit.norm == "taylor") return l; // --fit taylor: measure every path on --fit-rays, as before
  fit::PathFitOptions m = l.path;
  m.test = measure.rays;
  m.domain.max_candidates = std::max<std::size_t>(200 * measure.rays, 100000);
  m.domain.stop_early = true; // a ghost whose domain passes almost nothing costs a few chunks
  l.measure = m;
  l.measure_budget = measure.budget_for();
  l.measure_ghosts = measure.paths == "all" || measure.paths == "auto";
  if (measure.paths == "auto") l.measure_ghosts_max_paths = MeasureCliOptions::kAutoAllPaths;
  return l;
}

// Whether measuring has anything to do: with --measure none, only --fit measures (what it fits;
// --fit taylor: every path).
inline bool measures(const FitCliOptions& fit, const MeasureCliOptions& measure) {
  return measure.paths != "none" || !fit.norm.empty();
}

} // namespace polyc::cli
