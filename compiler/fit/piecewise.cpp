// Ring-wise fitting and evaluation of piecewise polynomial systems.
#include "compiler/fit/piecewise.h"

#include "compiler/fit/cost.h"
#include "compiler/optics/field_map.h"
#include "polyc/polyc.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace polyc::fit {
namespace {

int input_index(const poly::PolySystem& model, const char* name) {
  for (std::size_t v = 0; v < model.inputs.size(); ++v)
    if (model.inputs[v].name == name) return int(v);
  throw std::invalid_argument(std::string("fit: piecewise split needs an input '") + name + "' in '" + model.name +
                              "'");
}

// The direction inputs, in whichever field coordinates the system takes them.
int field_input_index(const poly::PolySystem& model, char axis) {
  for (optics::FieldMap m : {optics::FieldMap::Cosines, optics::FieldMap::Equidistant, optics::FieldMap::Stereographic,
                             optics::FieldMap::Equisolid})
    for (std::size_t v = 0; v < model.inputs.size(); ++v)
      if (model.inputs[v].name == optics::field_input_name(m, axis)) return int(v);
  return input_index(model, axis == 'x' ? POLYC_INPUT_DX : POLYC_INPUT_DY);
}

double radius(const std::vector<poly::Variable>& inputs, int a, int b, const double* physical) {
  const double ua = (physical[a] - inputs[a].offset) / inputs[a].scale;
  const double ub = (physical[b] - inputs[b].offset) / inputs[b].scale;
  return std::sqrt(ua * ua + ub * ub);
}

SampleSet subset(const SampleSet& s, const std::vector<double>& rho, double lo, double hi) {
  SampleSet out;
  out.input_names = s.input_names;
  out.output_names = s.output_names;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (rho[i] >= lo && rho[i] < hi) out.append(s.input(i), s.value(i));
  return out;
}

} // namespace

std::size_t PiecewiseSystem::piece_of(const double* physical) const {
  const double rho = radius(pieces.front().inputs, u_input, v_input, physical);
  return std::size_t(std::upper_bound(breaks.begin(), breaks.end(), rho) - breaks.begin());
}

void PiecewiseSystem::evaluate(const double* physical, double* out) const {
  poly::evaluate(pieces[piece_of(physical)], physical, out);
}

PiecewiseFit fit_piecewise(const poly::PolySystem& model, const SampleSet& training, const SampleSet& pool,
                           const FitOptions& options, const PiecewiseOptions& piecewise,
                           const ExchangeOptions& exchange) {
  if (piecewise.pieces < 1 || piecewise.pieces > 64)
    throw std::invalid_argument("fit: " + std::to_string(piecewise.pieces) + " pieces (1..64 supported)");
  PiecewiseFit result;
  PiecewiseSystem& ps = result.system;
  ps.split = piecewise.split;
  const bool pupil = piecewise.split == SplitBy::Pupil;
  ps.u_input = pupil ? input_index(model, POLYC_INPUT_X) : field_input_index(model, 'x');
  ps.v_input = pupil ? input_index(model, POLYC_INPUT_Y) : field_input_index(model, 'y');
  std::vector<double> rho(training.size()), pool_rho(pool.size());
  for (std::size_t i = 0; i < training.size(); ++i)
    rho[i] = radius(model.inputs, ps.u_input, ps.v_input, training.input(i));
  for (std::size_t i = 0; i < pool.size(); ++i)
    pool_rho[i] = radius(model.inputs, ps.u_input, ps.v_input, pool.input(i));
  std::vector<double> sorted = rho;
  std::sort(sorted.begin(), sorted.end());
  for (int k = 1; k < piecewise.pieces && !sorted.empty(); ++k)
    ps.breaks.push_back(sorted[sorted.size() * std::size_t(k) / std::size_t(piecewise.pieces)]);
  for (int k = 0; k < piecewise.pieces; ++k) {
    const double lo = k == 0 ? -HUGE_VAL : ps.breaks[k - 1];
    const double hi = k + 1 == piecewise.pieces ? HUGE_VAL : ps.breaks[k];
    const SampleSet piece_training = subset(training, rho, lo - piecewise.overlap, hi + piecewise.overlap);
    const SampleSet piece_pool = subset(pool, pool_rho, lo, hi);
    ExchangeReport report;
    FitResult fit;
    try {
      fit = fit_exchange(model, piece_training, piece_pool, options, exchange, &report);
    } catch (const FitError& e) {
      throw FitError(std::string(e.what()) + " [piece " + std::to_string(k + 1) + " of " +
                     std::to_string(piecewise.pieces) + "]");
    }
    fit.system.name = model.name + "_piece" + std::to_string(k + 1);
    ps.pieces.push_back(fit.system);
    result.pieces.push_back(std::move(fit));
    result.exchanges.push_back(report);
  }
  return result;
}

Accuracy measure(const PiecewiseSystem& system, const SampleSet& samples) {
  std::vector<std::string> inputs, outputs;
  for (const auto& v : system.pieces.front().inputs) inputs.push_back(v.name);
  for (const auto& o : system.pieces.front().outputs) outputs.push_back(o.name);
  return measure([&](const double* in, double* out) { system.evaluate(in, out); }, inputs, outputs, samples);
}

std::vector<BoundaryJump> boundary_jumps(const PiecewiseSystem& system, const SampleSet& samples, double band) {
  std::vector<BoundaryJump> jumps;
  if (system.pieces.size() < 2) return jumps;
  const poly::PolySystem& first = system.pieces.front();
  int ox = -1, oy = -1;
  for (std::size_t k = 0; k < first.outputs.size(); ++k) {
    if (first.outputs[k].name == POLYC_OUTPUT_X) ox = int(k);
    if (first.outputs[k].name == POLYC_OUTPUT_Y) oy = int(k);
  }
  if (ox < 0 || oy < 0) throw std::invalid_argument("fit: boundary jumps need outputs x and y");
  std::vector<double> a(first.outputs.size()), b(first.outputs.size());
  for (std::size_t k = 0; k < system.breaks.size(); ++k) {
    BoundaryJump j;
    j.rho = system.breaks[k];
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const double rho = radius(first.inputs, system.u_input, system.v_input, samples.input(i));
      if (std::abs(rho - j.rho) > band) continue;
      poly::evaluate(system.pieces[k], samples.input(i), a.data());
      poly::evaluate(system.pieces[k + 1], samples.input(i), b.data());
      j.max_jump = std::max(j.max_jump, std::hypot(a[ox] - b[ox], a[oy] - b[oy]));
      ++j.samples;
    }
    jumps.push_back(j);
  }
  return jumps;
}

std::size_t piecewise_flops(const PiecewiseSystem& system) {
  std::size_t worst = 0;
  for (const auto& p : system.pieces) worst = std::max(worst, cost_of(p).flops);
  // ρ² = u² + v² on the already normalized inputs (a multiply and an FMA) and one comparison per
  // boundary (compared with the squared boundaries).
  return worst + (system.pieces.size() > 1 ? 3 + system.breaks.size() : 0);
}

} // namespace polyc::fit
