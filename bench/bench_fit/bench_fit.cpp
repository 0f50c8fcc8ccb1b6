// bench_fit: for one lens path, per degree, the error over the whole plausible domain of the
// Taylor polynomial and of fitted polynomials of the same basis (least squares, minimax), with
// their cost (terms, FLOPs per ray) and the fitting time. One table row per (degree, method).
//   bench_fit --lens lenses/brendel-tessar.lens --degrees 3,5,7 --norms lsq,minimax
#include "compiler/fit/cost.h"
#include "compiler/fit/path_fit.h"
#include "compiler/fit/piecewise.h"
#include "compiler/fit/rng.h"
#include "compiler/paths/expand.h"
#include "frontend/load.h"
#include "frontend/text_util.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>

using namespace polyc;

namespace {

void row(const char* lens, const std::string& param, int degree, const std::string& method, const fit::Cost& cost,
         const fit::Accuracy& a, const std::vector<std::string>& outputs, double seconds) {
  std::printf("%-22s %-7s %2d %-8s %5zu %6zu", lens, param.c_str(), degree, method.c_str(), cost.terms, cost.flops);
  for (const std::string& o : outputs) {
    const fit::OutputError* e = a.find(o);
    if (e) std::printf(" %10.4g %10.4g", 1e3 * e->max_abs, 1e3 * e->rms);
  }
  if (a.has_position) std::printf(" %10.4g %10.4g", 1e3 * a.position_max, 1e3 * a.position_rms);
  std::printf(" %8.2f\n", seconds);
  std::fflush(stdout);
}

// Rays re-labelled by their exact position on the stop plane: inputs (stop1_x, stop1_y, dx, dy, ...),
// outputs `outputs`.
fit::SampleSet at_stop_plane(const fit::SampleSet& s, const std::vector<std::string>& outputs) {
  fit::SampleSet out;
  out.input_names = s.input_names;
  out.output_names = outputs;
  const int sx = s.output_index("stop1_x"), sy = s.output_index("stop1_y");
  if (sx < 0 || sy < 0) throw std::runtime_error("the path records no stop pass");
  std::vector<int> cols;
  for (const std::string& o : outputs) cols.push_back(s.output_index(o));
  std::vector<double> in(s.input_names.size()), val(outputs.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    std::copy(s.input(i), s.input(i) + in.size(), in.begin());
    in[0] = s.value(i)[sx];
    in[1] = s.value(i)[sy];
    for (std::size_t k = 0; k < cols.size(); ++k) val[k] = s.value(i)[cols[k]];
    out.append(in.data(), val.data());
  }
  return out;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"Taylor vs fitted polynomials over a light path's whole plausible domain"};
  std::string lens_file = std::string(POLYC_SOURCE_DIR) + "/lenses/brendel-tessar.lens";
  std::string degrees = "3,5,7,9", norms = "lsq,minimax", param = "pupil", field = "box", outputs_arg = "x,y";
  std::string path_name = "image", basis = "pattern";
  std::size_t training = 100000, test = 100000, budget = 0;
  std::uint64_t seed = 1;
  int threads = 2, extra_degree = 0;
  double margin = 1.25, scale = 1.0;
  bool verbose = false;
  int iterations = 60;
  double gap = 0.005, p_max = 256;
  std::string minimax = "lp";
  std::size_t pool_size = 0;
  int rounds = 4, pieces = 1;
  std::string split_by = "pupil", field_map = "cosines";
  app.add_option("--lens", lens_file, "lens file");
  app.add_option("--degrees", degrees, "comma-separated degrees");
  app.add_option("--norms", norms, "comma-separated: lsq, minimax");
  app.add_option("--parameterization", param, "pupil | vertex | stop");
  app.add_option("--field", field, "box (sensor frame) | disc (through the frame corners)");
  app.add_option("--field-map", field_map, "direction inputs: cosines | equidistant | stereographic | equisolid");
  app.add_option("--outputs", outputs_arg, "outputs to fit and report");
  app.add_option("--basis", basis, "pattern (Taylor's monomials) | symmetric (all mirror-symmetric to the degree)");
  app.add_option("--extra-degree", extra_degree, "symmetric basis: degree above the Taylor degree");
  app.add_option("--terms", budget, "term budget per output (0: all)");
  app.add_option("--train", training, "training rays");
  app.add_option("--test", test, "test rays");
  app.add_option("--seed", seed, "seed");
  app.add_option("--threads", threads, "threads");
  app.add_option("--margin", margin, "position sampling margin over the entrance radius");
  app.add_option("--scale", scale, "share of the domain (pupil and field), e.g. 0.5 for the central region");
  app.add_flag("--verbose,-v", verbose, "per output fit diagnostics");
  app.add_option("--iterations", iterations, "Lawson: weighted solves at most");
  app.add_option("--gap", gap, "Lawson: relative gap to the lower bound to stop at");
  app.add_option("--pmax", p_max, "minimax: largest p of the L_p continuation");
  app.add_option("--minimax", minimax, "minimax algorithm: lp | lawson");
  app.add_option("--pool", pool_size, "minimax: pool rays for the exchange (0: none)");
  app.add_option("--rounds", rounds, "minimax: exchange rounds at most");
  app.add_option("--pieces", pieces, "also fit piecewise polynomials with this many rings (1: no)");
  app.add_option("--split", split_by, "piecewise rings of: pupil | field");
  CLI11_PARSE(app, argc, argv);

  try {
    LensFile file = frontend::load_lens(lens_file);
    Scene scene = file.scene;
    // "stop": positions on the stop plane, directions of the incoming light. No Taylor expansion
    // exists for it here (the paths stage expands at the pupil or the vertex); the fit needs only
    // samples, so rays are drawn at the entrance pupil and re-labelled by their exact stop position.
    const bool stop_plane = param == "stop";
    scene.parameterization = stop_plane ? "pupil" : param;
    scene.field_map = field_map;
    scene.ghosts = false;
    scene.out_stop_passes = stop_plane;
    scene.out_transmittance = false;
    const std::string lens_name = file.lens.name.empty() ? lens_file : file.lens.name;
    const std::vector<std::string> outputs = frontend::split_list(outputs_arg);
    std::printf("# field map %s\n", field_map.c_str());
    std::printf("# %s, path %s, parameterization %s, field %s, %zu training / %zu test rays, seed %llu\n",
                lens_name.c_str(), path_name.c_str(), param.c_str(), field.c_str(), training, test,
                (unsigned long long)seed);
    std::printf("# errors in um: per output max rms, then |(dx,dy)| max rms; time in s\n");
    std::printf("%-22s %-7s %2s %-8s %5s %6s", "lens", "param", "N", "method", "terms", "flops");
    for (const std::string& o : outputs) std::printf(" %10s %10s", (o + "_max").c_str(), (o + "_rms").c_str());
    std::printf(" %10s %10s %8s\n", "pos_max", "pos_rms", "time");
    bool first = true;
    fit::SampleSet test_set, training_set, pool_set;
    for (const std::string& ds : frontend::split_list(degrees)) {
      const int degree = std::stoi(ds);
      const paths::ExpansionSetup setup = paths::make_setup(file.lens, scene, degree);
      if (first)
        for (const std::string& n : setup.plane.notes) std::printf("# note: %s\n", n.c_str());
      const paths::LightPath path = paths::image_path(file.lens, setup.path_options);
      const auto t0 = std::chrono::steady_clock::now();
      poly::PolySystem taylor = paths::expand_path(path, setup);
      const double expand_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      // Keep only the reported outputs.
      poly::PolySystem reduced = taylor;
      reduced.outputs.clear();
      for (const auto& o : taylor.outputs)
        for (const std::string& n : outputs)
          if (o.name == n) reduced.outputs.push_back(o);
      taylor = reduced;

      fit::PathFitOptions o;
      o.training = training;
      o.test = test;
      o.seed = seed;
      o.domain.position_margin = margin;
      o.domain.field = field == "disc" ? fit::FieldShape::Disc : fit::FieldShape::Box;
      o.domain.pupil_scale = scale;
      o.domain.field_scale = scale;
      o.domain.threads = threads;
      o.fit.threads = threads;
      o.fit.term_budget = budget;
      o.fit.max_iterations = iterations;
      o.fit.minimax_gap = gap;
      o.fit.p_max = p_max;
      o.fit.minimax = minimax == "lawson" ? fit::MinimaxMethod::Lawson : fit::MinimaxMethod::LpContinuation;
      if (basis == "symmetric") {
        o.fit.basis = fit::BasisChoice::Symmetric;
        o.fit.degree = degree + extra_degree;
      }
      if (first) {
        fit::SamplingStats st;
        test_set = fit::test_rays(path, setup, o, &st);
        std::printf("# entrance plane z = %.3f mm, radius %.3f x %.3f mm, field |dx| <= %.4f |dy| <= %.4f; "
                    "%zu of %zu candidates pass (%zu vignetted, %zu failed), %.1f s\n",
                    setup.plane.z, setup.plane.radius_x, setup.plane.radius_y, setup.plane.max_dx, setup.plane.max_dy,
                    st.accepted, st.candidates, st.vignetted, st.failed, st.seconds);
        // The domain does not depend on the degree: sample once.
        training_set = fit::sample_path(path, setup, training, fit::stream_seed(seed, 0), o.domain);
        if (pool_size) pool_set = fit::sample_path(path, setup, pool_size, fit::stream_seed(seed, 2), o.domain);
        if (stop_plane) {
          test_set = at_stop_plane(test_set, outputs);
          training_set = at_stop_plane(training_set, outputs);
          if (pool_size) pool_set = at_stop_plane(pool_set, outputs);
        }
        first = false;
      }
      if (stop_plane) {
        // An empty model over (stop x, y, dx, dy): the symmetric basis of the degree is fitted.
        const double r = file.lens.surfaces[std::size_t(file.lens.stop_index)].semi_aperture;
        taylor.inputs[std::size_t(setup.layout.x)].scale = r;
        taylor.inputs[std::size_t(setup.layout.y)].scale = r;
        for (auto& out : taylor.outputs) out.terms.clear();
        o.fit.basis = fit::BasisChoice::Symmetric;
        o.fit.degree = degree + extra_degree;
      } else {
        row(lens_name.c_str(), param, degree, "taylor", fit::cost_of(taylor), fit::measure(taylor, test_set), outputs,
            expand_s);
      }
      fit::ExchangeOptions xo;
      xo.rounds = rounds;
      for (const std::string& n : frontend::split_list(norms)) {
        o.fit.norm = fit::parse_norm(n);
        const auto t1 = std::chrono::steady_clock::now();
        fit::ExchangeReport xr;
        const fit::FitResult r = fit::fit_exchange(taylor, training_set, pool_set, o.fit, xo, &xr);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
        row(lens_name.c_str(), param, degree, n, fit::cost_of(r.system), fit::measure(r.system, test_set), outputs, s);
        if (pieces > 1) {
          fit::PiecewiseOptions po;
          po.pieces = pieces;
          po.split = split_by == "field" ? fit::SplitBy::Field : fit::SplitBy::Pupil;
          const auto t2 = std::chrono::steady_clock::now();
          const fit::PiecewiseFit pw = fit::fit_piecewise(taylor, training_set, pool_set, o.fit, po, xo);
          const double s2 = std::chrono::duration<double>(std::chrono::steady_clock::now() - t2).count();
          fit::Cost pc = fit::cost_of(pw.system.pieces.front());
          pc.flops = fit::piecewise_flops(pw.system);
          row(lens_name.c_str(), param, degree, "pw" + std::to_string(pieces) + "-" + n, pc,
              fit::measure(pw.system, test_set), outputs, s2);
          std::printf("#   ring boundaries (rho: max jump of |(x, y)| um over test rays within 0.01):");
          for (const fit::BoundaryJump& j : fit::boundary_jumps(pw.system, test_set))
            std::printf(" %.3f: %.3g (%zu rays)", j.rho, 1e3 * j.max_jump, j.samples);
          std::printf("\n");
        }
        if (verbose && xr.rounds) {
          std::printf("#   exchange: %d rounds, %zu pool rays added, pool max / training max:", xr.rounds, xr.added);
          for (double v : xr.pool_max) std::printf(" %.3f", v);
          std::printf("\n");
        }
        if (verbose)
          for (const fit::OutputFit& f : r.outputs)
            if (f.fitted)
              std::printf("#   %s: basis %zu, terms %zu, train max %.4g um rms %.4g um, lower bound %.4g um, "
                          "%d solves, independence %.3g %s\n",
                          f.name.c_str(), f.basis_size, f.terms, 1e3 * f.train_max, 1e3 * f.train_rms,
                          1e3 * f.lower_bound, f.solves, f.independence, f.note.c_str());
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_fit: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
