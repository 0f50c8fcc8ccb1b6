// Fit or measure every compiled path of a lens against the exact tracer.
#include "compiler/fit/path_lens.h"

#include "compiler/fit/cost.h"
#include "compiler/paths/expand.h"
#include "polyc/polyc.h"

#include <chrono>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace polyc::fit {
namespace {

void check_inputs(const poly::PolySystem& system, const paths::ExpansionSetup& setup) {
  bool same = system.inputs.size() == setup.inputs.size();
  for (std::size_t v = 0; same && v < system.inputs.size(); ++v)
    same = system.inputs[v].name == setup.inputs[v].name && system.inputs[v].offset == setup.inputs[v].offset &&
           system.inputs[v].scale == setup.inputs[v].scale;
  if (!same)
    throw std::invalid_argument("fit: the inputs of '" + system.name +
                                "' are not those of the lens's scene (was it built with other scene options?)");
}

} // namespace

std::vector<PathAccuracy> fit_lens_systems(const LensSystem& lens, const Scene& scene,
                                           std::vector<poly::PolySystem>& systems, const LensFitOptions& options) {
  std::vector<PathAccuracy> report;
  std::size_t spent = 0; // candidate rays traced for the paths that are only measured
  for (poly::PolySystem& system : systems) {
    const auto t0 = std::chrono::steady_clock::now();
    PathAccuracy acc;
    acc.path = system.name;
    const paths::ExpansionSetup setup = paths::make_setup(lens, scene, std::max(1, system.degree));
    check_inputs(system, setup);
    const paths::LightPath path = paths::path_named(lens, system.name, setup.path_options);
    acc.taylor_flops = cost_of(system).flops;
    system.accuracy = {}; // Taylor, not measured, until a measurement says otherwise
    const bool fitting = options.fit && (options.ghosts || !path.ghost);
    if (!fitting && path.ghost && (!options.measure_ghosts || systems.size() > options.measure_ghosts_max_paths)) {
      acc.unmeasured = PathAccuracy::Unmeasured::Skipped;
      report.push_back(std::move(acc));
      continue;
    }
    PathFitOptions measuring = options.measure.value_or(options.path);
    const std::size_t left = options.measure_budget > spent ? options.measure_budget - spent : 0;
    if (!fitting && options.measure_budget > 0) {
      if (left == 0) {
        acc.unmeasured = PathAccuracy::Unmeasured::Budget;
        acc.note = "not measured: the measuring budget (" + std::to_string(options.measure_budget) +
                   " candidate rays) was spent on the paths before";
        system.accuracy = path_accuracy(acc.taylor, "taylor");
        report.push_back(std::move(acc));
        continue;
      }
      measuring.domain.budget = left;
    }
    try {
      if (!fitting) {
        SamplingStats stats;
        try {
          acc.taylor = measure(system, test_rays(path, setup, measuring, &stats));
          acc.candidates = stats.candidates;
          spent += stats.candidates;
        } catch (const FitError&) {
          acc.candidates = stats.candidates;
          spent += stats.candidates;
          acc.unmeasured = stats.over_budget ? PathAccuracy::Unmeasured::Budget : PathAccuracy::Unmeasured::TooFewRays;
          if (acc.unmeasured == PathAccuracy::Unmeasured::Budget)
            acc.note = "not measured: what was left of the measuring budget (" +
                       std::to_string(options.measure_budget) + " candidate rays) would not find its " +
                       std::to_string(measuring.test) + " test rays (" + std::to_string(stats.accepted) + " found)";
          throw;
        }
      } else {
        const PathFit f = fit_path(path, setup, system, options.path);
        acc.taylor = f.taylor;
        acc.fitted_accuracy = f.fitted;
        acc.fitted_flops = cost_of(f.fit.system).flops;
        const bool better = !options.keep_better || !f.fitted.has_position ||
                            f.fitted.position_max <= f.taylor.position_max;
        if (better) {
          system = f.fit.system;
          acc.fitted = true;
          acc.method = norm_name(options.path.fit.norm);
          system.accuracy = path_accuracy(f.fitted, acc.method);
        } else {
          acc.note = "kept Taylor: the fit measured worse on the test rays";
        }
      }
    } catch (const FitError& e) {
      if (acc.note.empty()) acc.note = std::string(fitting ? "kept Taylor: " : "not measured: ") + e.what();
      if (fitting) { // the fit failed, the domain may still be measurable
        try {
          acc.taylor = measure(system, test_rays(path, setup, options.path));
        } catch (const FitError&) {
          acc.note += " (not measured)";
          acc.unmeasured = PathAccuracy::Unmeasured::TooFewRays;
        }
      }
    }
    if (!acc.fitted) system.accuracy = path_accuracy(acc.taylor, "taylor");
    acc.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    report.push_back(std::move(acc));
  }
  return report;
}

MeasureSummary summarize(const std::vector<PathAccuracy>& report) {
  MeasureSummary m;
  m.paths = report.size();
  for (const PathAccuracy& a : report) {
    m.candidates += a.candidates;
    if (a.fitted) ++m.fitted;
    switch (a.unmeasured) {
    case PathAccuracy::Unmeasured::No: m.measured += a.fitted || a.taylor.samples > 0 ? 1 : 0; break;
    case PathAccuracy::Unmeasured::Skipped: ++m.skipped; break;
    case PathAccuracy::Unmeasured::TooFewRays: ++m.too_few; break;
    case PathAccuracy::Unmeasured::Budget: ++m.over_budget; break;
    }
  }
  return m;
}

std::string format_summary(const MeasureSummary& m, std::size_t budget) {
  std::ostringstream o;
  o << "# measured " << m.measured << " of " << m.paths << " paths";
  if (m.fitted > 0) o << " (" << m.fitted << " fitted)";
  std::vector<std::string> left;
  if (m.too_few > 0) left.push_back(std::to_string(m.too_few) + " whose domains pass too few rays");
  if (m.over_budget > 0) left.push_back(std::to_string(m.over_budget) + " beyond the measuring budget");
  if (m.skipped > 0) left.push_back(std::to_string(m.skipped) + " not asked for (--measure)");
  for (std::size_t k = 0; k < left.size(); ++k) o << (k == 0 ? "; not measured: " : ", ") << left[k];
  o << "; " << m.candidates << " candidate rays traced";
  if (budget > 0) o << " of a budget of " << budget;
  o << "\n";
  return o.str();
}

std::string format_accuracy(const std::vector<poly::PolySystem>& systems, const std::vector<PathAccuracy>& comparison) {
  const bool compare = comparison.size() == systems.size() && !systems.empty();
  std::ostringstream o;
  char line[256];
  o << "# sensor-position error |(dx, dy)| over each path's plausible domain, um (max / rms), on test rays\n";
  std::snprintf(line, sizeof line, "%-12s %-8s %9s %9s %7s %6s", "path", "method", "max", "rms", "rays", "flops");
  o << line;
  if (compare) {
    std::snprintf(line, sizeof line, " %9s %9s %6s %7s", "tay_max", "tay_rms", "flops", "time_s");
    o << line;
  }
  o << "\n";
  auto um = [](bool known, double mm) {
    char b[32];
    if (known) std::snprintf(b, sizeof b, "%9.4g", 1e3 * mm);
    else std::snprintf(b, sizeof b, "%9s", "-");
    return std::string(b);
  };
  for (std::size_t p = 0; p < systems.size(); ++p) {
    const poly::PolySystem& s = systems[p];
    const poly::Accuracy& a = s.accuracy;
    const std::string rays = a.measured() ? std::to_string(a.rays) : "-";
    std::snprintf(line, sizeof line, "%-12s %-8s %s %s %7s %6zu", s.name.c_str(), a.method.c_str(),
                  um(a.measured(), a.max_error).c_str(), um(a.measured(), a.rms_error).c_str(), rays.c_str(),
                  cost_of(s).flops);
    o << line;
    if (compare) {
      const PathAccuracy& c = comparison[p];
      const bool taylor = c.taylor.has_position && c.taylor.samples > 0;
      std::snprintf(line, sizeof line, " %s %s %6zu %7.2f", um(taylor, c.taylor.position_max).c_str(),
                    um(taylor, c.taylor.position_rms).c_str(), c.taylor_flops, c.seconds);
      o << line;
    }
    o << "\n";
    if (compare && !comparison[p].note.empty()) o << "#   " << s.name << ": " << comparison[p].note << "\n";
  }
  if (compare) o << format_summary(summarize(comparison), 0);
  return o.str();
}

} // namespace polyc::fit
