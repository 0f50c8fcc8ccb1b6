// Least-squares and minimax (L_p continuation, Lawson) fits of a monomial basis to exact traces;
// the exchange with a pool of rays; term selection.
#include "compiler/fit/fit.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <thread>

namespace polyc::fit {
namespace {

constexpr int kBlockRows = 256; // rows per Householder block: the block stays in cache

std::vector<std::string> column_names(const Basis& basis, const std::vector<poly::Variable>& inputs) {
  std::vector<std::string> names;
  for (const auto& e : basis.monomials) names.push_back(describe(e, inputs, basis.variables));
  return names;
}

// One weighted least-squares pass over the rows `rows` (all rows when empty) with weights w
// (none: 1). Returns the QR; the caller solves it.
StreamingQR accumulate(const Basis& basis, const std::vector<double>& u, const std::vector<double>& b,
                       const std::vector<std::size_t>& rows, const std::vector<double>* w) {
  const int n = int(basis.size());
  const int V = basis.variables;
  StreamingQR qr(n, 1);
  std::vector<double> block(std::size_t(kBlockRows) * n), rhs(kBlockRows), row(n),
      scratch(std::size_t(V) * (poly::kMaxDegree + 1));
  const std::size_t m = rows.empty() ? b.size() : rows.size();
  for (std::size_t start = 0; start < m; start += kBlockRows) {
    const int k = int(std::min<std::size_t>(kBlockRows, m - start));
    for (int i = 0; i < k; ++i) {
      const std::size_t r = rows.empty() ? start + i : rows[start + i];
      evaluate_basis(basis, u.data() + r * V, scratch.data(), row.data());
      const double s = w ? std::sqrt((*w)[r]) : 1.0;
      for (int j = 0; j < n; ++j) block[std::size_t(j) * k + i] = s * row[j];
      rhs[i] = s * b[r];
    }
    qr.add_rows(block.data(), rhs.data(), k);
  }
  return qr;
}

// Residuals r_i = Σ c_j φ_j(u_i) − b_i on every row.
void residuals(const Basis& basis, const std::vector<double>& u, const std::vector<double>& b,
               const std::vector<double>& c, std::vector<double>& r) {
  const int n = int(basis.size());
  const int V = basis.variables;
  std::vector<double> row(n), scratch(std::size_t(V) * (poly::kMaxDegree + 1));
  r.resize(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    evaluate_basis(basis, u.data() + i * V, scratch.data(), row.data());
    double s = 0.0;
    for (int j = 0; j < n; ++j) s += c[j] * row[j];
    r[i] = s - b[i];
  }
}

void max_rms(const std::vector<double>& r, double& max_abs, double& rms) {
  max_abs = 0.0;
  double s = 0.0;
  for (double v : r) {
    max_abs = std::max(max_abs, std::abs(v));
    s += v * v;
  }
  rms = r.empty() ? 0.0 : std::sqrt(s / r.size());
}

// The checks that turn an ill-posed problem into a message instead of garbage coefficients.
void check_problem(const Basis& basis, const std::vector<double>& u, const std::vector<double>& b,
                   const FitOptions& options, const std::string& label, const std::vector<poly::Variable>& inputs) {
  const std::size_t m = b.size(), n = basis.size();
  const int V = basis.variables;
  if (n == 0) throw FitError("fit: output '" + label + "' has an empty basis: nothing to fit");
  const double need = std::ceil(options.min_samples_per_term * double(n));
  if (double(m) < need)
    throw FitError("fit: too few rays for output '" + label + "': " + std::to_string(m) + " training rays for " +
                   std::to_string(n) + " coefficients (at least " + std::to_string(std::size_t(need)) +
                   " needed: sample more rays, lower the degree or set a term budget)");
  for (std::size_t i = 0; i < m; ++i)
    if (!std::isfinite(b[i]))
      throw FitError("fit: the exact value of output '" + label + "' is not finite at training ray " +
                     std::to_string(i) + " (the sampler must only keep rays that pass)");
  for (int v = 0; v < V; ++v) {
    bool used = false;
    for (const auto& e : basis.monomials) used |= e[v] > 0;
    if (!used) continue;
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (std::size_t i = 0; i < m; ++i) {
      const double x = u[i * V + v];
      if (!std::isfinite(x)) throw FitError("fit: training ray " + std::to_string(i) + " has a non-finite input");
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    if (!(hi - lo > 1e-9 * std::max(1.0, std::abs(hi)))) {
      const std::string name = v < int(inputs.size()) ? inputs[v].name : "u" + std::to_string(v);
      throw FitError("fit: degenerate domain for output '" + label + "': input '" + name + "' takes a single value (" +
                     std::to_string(lo) + " normalized) on all " + std::to_string(m) +
                     " training rays, but the basis has terms in it (sample it over a range, or make it a "
                     "constant of the model)");
    }
  }
}

} // namespace

std::vector<double> normalized_inputs(const poly::PolySystem& model, const SampleSet& samples) {
  const std::size_t V = model.inputs.size();
  if (samples.input_names.size() != V)
    throw std::invalid_argument("fit: the samples have " + std::to_string(samples.input_names.size()) +
                                " inputs, the model '" + model.name + "' has " + std::to_string(V));
  for (std::size_t v = 0; v < V; ++v) {
    if (samples.input_names[v] != model.inputs[v].name)
      throw std::invalid_argument("fit: sample input " + std::to_string(v) + " is '" + samples.input_names[v] +
                                  "', the model's is '" + model.inputs[v].name + "'");
    if (!(model.inputs[v].scale != 0.0) || !std::isfinite(model.inputs[v].scale))
      throw FitError("fit: input '" + model.inputs[v].name + "' of '" + model.name + "' has scale " +
                     std::to_string(model.inputs[v].scale) + ": its range is degenerate");
  }
  std::vector<double> u(samples.inputs.size());
  for (std::size_t i = 0; i < samples.size(); ++i)
    for (std::size_t v = 0; v < V; ++v)
      u[i * V + v] = (samples.inputs[i * V + v] - model.inputs[v].offset) / model.inputs[v].scale;
  return u;
}

namespace {

// Residuals and their maximum for c + α d, given r(c) and A d.
double max_along(const std::vector<double>& r, const std::vector<double>& ad, double alpha) {
  double mx = 0.0;
  for (std::size_t i = 0; i < r.size(); ++i) mx = std::max(mx, std::abs(r[i] + alpha * ad[i]));
  return mx;
}

// The weighted solves of the maximum-norm fits. Rows whose weight is negligible are skipped,
// except a fixed, evenly spread subset kept at the floor weight, which keeps every coefficient
// determined when the weight concentrates on a few rays (a singular Hessian otherwise).
class WeightedSolver {
public:
  WeightedSolver(const Basis& basis, const std::vector<double>& u, const std::vector<double>& targets,
                 const FitOptions& options, const std::vector<std::string>& names)
      : basis_(basis), u_(u), b_(targets), options_(options), names_(names) {
    const std::size_t m = targets.size(), keep = std::min(m, 8 * basis.size());
    regular_.assign(m, false);
    for (std::size_t k = 0; k < keep; ++k) regular_[k * m / keep] = true;
  }

  // Weighted least squares with weights w (max 1). Returns false when the rows that carry
  // weight do not determine the coefficients. *lower: Lawson's bound sqrt(Σ w r² / Σ w) ≤ the
  // best maximum error over these rays.
  bool solve(std::vector<double>& w, std::vector<double>& c, double* lower) {
    std::vector<std::size_t> rows;
    double wsum = 0.0;
    for (std::size_t i = 0; i < w.size(); ++i) {
      if (w[i] < kFloor) {
        if (!regular_[i]) continue;
        w[i] = kFloor;
      }
      rows.push_back(i);
      wsum += w[i];
    }
    if (rows.size() < basis_.size() + 1) return false;
    StreamingQR qr = accumulate(basis_, u_, b_, rows, &w);
    try {
      c = qr.solve(options_.rank_tolerance * 1e-3, names_);
    } catch (const FitError&) {
      return false;
    }
    ++solves;
    if (lower) *lower = std::sqrt(qr.residual_sum_of_squares() / wsum);
    return true;
  }

  int solves = 0;
  static constexpr double kFloor = 1e-12; // relative weight below which a ray is left out

private:
  const Basis& basis_;
  const std::vector<double>& u_;
  const std::vector<double>& b_;
  const FitOptions& options_;
  const std::vector<std::string>& names_;
  std::vector<bool> regular_;
};

} // namespace

BasisFit fit_basis(const Basis& basis, const std::vector<double>& u, const std::vector<double>& targets, Norm norm,
                   const FitOptions& options, const std::string& label, const std::vector<poly::Variable>& inputs,
                   const std::vector<double>* start) {
  check_problem(basis, u, targets, options, label, inputs);
  const std::vector<std::string> names = column_names(basis, inputs);
  const std::size_t m = targets.size();
  BasisFit fit;
  StreamingQR qr = accumulate(basis, u, targets, {}, nullptr);
  try {
    fit.coefficients = qr.solve(options.rank_tolerance, names);
  } catch (const FitError& e) {
    throw FitError(std::string(e.what()) + " [output '" + label + "']");
  }
  fit.independence = qr.independence();
  fit.solves = 1;
  std::vector<double> r;
  residuals(basis, u, targets, fit.coefficients, r);
  max_rms(r, fit.train_max, fit.train_rms);
  if (norm == Norm::LeastSquares || fit.train_max == 0.0) return fit;
  if (start && start->size() == basis.size()) { // warm start: a previous fit of the same basis
    std::vector<double> rs;
    residuals(basis, u, targets, *start, rs);
    double mx, rms;
    max_rms(rs, mx, rms);
    if (mx < fit.train_max) {
      fit.coefficients = *start;
      fit.train_max = mx;
      fit.train_rms = rms;
      r.swap(rs);
    }
  }

  WeightedSolver solver(basis, u, targets, options, names);
  std::vector<double> w(m), c = fit.coefficients, cw, ad;
  auto keep_if_better = [&](const std::vector<double>& coefficients, const std::vector<double>& res) {
    double mx, rms;
    max_rms(res, mx, rms);
    if (!(mx < fit.train_max)) return false;
    fit.coefficients = coefficients;
    fit.train_max = mx;
    fit.train_rms = rms;
    return true;
  };
  auto converged = [&] { return fit.train_max - fit.lower_bound <= options.minimax_gap * fit.train_max; };

  if (options.minimax == MinimaxMethod::Lawson) {
    // Lawson's algorithm: w_i ← w_i |r_i|. Kept for comparison: on lens data its maximum
    // stalls far above the optimum (a weight that has decayed recovers only slowly).
    std::fill(w.begin(), w.end(), 1.0);
    int since_best = 0;
    for (int it = 1; it < options.max_iterations; ++it) {
      double lower = 0.0;
      if (!solver.solve(w, c, &lower)) break;
      fit.lower_bound = std::max(fit.lower_bound, lower);
      residuals(basis, u, targets, c, r);
      since_best = keep_if_better(c, r) ? 0 : since_best + 1;
      if (since_best >= 10 || converged()) break;
      double wmax = 0.0;
      for (std::size_t i = 0; i < m; ++i) wmax = std::max(wmax, w[i] *= std::abs(r[i]));
      if (!(wmax > 0.0)) break;
      for (double& v : w) v /= wmax;
    }
    fit.solves += solver.solves;
    return fit;
  }

  // L_p continuation: minimize Σ|r_i|^p for p rising from 2 by Newton steps. The Newton step
  // is the weighted least-squares solution c_w with weights (|r_i| / max|r|)^(p−2), damped:
  // c + (c_w − c)/(p − 1). The weights come from the current residuals each time, so no ray
  // loses its weight for good. Along the step direction, a few multiples of the damped length
  // are tried and the one with the smallest maximum error is taken (cheap: r changes linearly).
  // ‖r‖_∞ ≤ ‖r‖_p ≤ m^(1/p) ‖r‖_∞, so at p = p_max the L_p optimum is close to the minimax one.
  double p = start ? options.p_max : 2.0;
  int stalled = 0;
  const int V = basis.variables;
  std::vector<double> row(basis.size()), scratch(std::size_t(V) * (poly::kMaxDegree + 1));
  for (int it = 1; it < options.max_iterations; ++it) {
    p = std::min(options.p_max, p * 1.5);
    const double before = fit.train_max;
    double rmax = 0.0;
    for (double v : r) rmax = std::max(rmax, std::abs(v));
    for (std::size_t i = 0; i < m; ++i) w[i] = std::pow(std::abs(r[i]) / rmax, p - 2.0);
    double lower = 0.0;
    if (!solver.solve(w, cw, &lower)) break;
    fit.lower_bound = std::max(fit.lower_bound, lower);
    // Direction d = c_w − c and A d on every ray.
    for (std::size_t j = 0; j < c.size(); ++j) cw[j] -= c[j];
    ad.resize(m);
    for (std::size_t i = 0; i < m; ++i) {
      evaluate_basis(basis, u.data() + i * V, scratch.data(), row.data());
      double s = 0.0;
      for (std::size_t j = 0; j < row.size(); ++j) s += cw[j] * row[j];
      ad[i] = s;
    }
    double alpha = 1.0 / (p - 1.0), best_alpha = alpha, best = max_along(r, ad, alpha);
    for (double a = 2.0 * alpha; a <= 1.0 + 1e-12; a *= 2.0) {
      const double mx = max_along(r, ad, a);
      if (mx < best) {
        best = mx;
        best_alpha = a;
      }
    }
    for (std::size_t j = 0; j < c.size(); ++j) c[j] += best_alpha * cw[j];
    for (std::size_t i = 0; i < m; ++i) r[i] += best_alpha * ad[i];
    keep_if_better(c, r);
    if (converged()) break;
    if (p >= options.p_max) stalled = fit.train_max < before * (1.0 - 1e-4) ? 0 : stalled + 1;
    if (stalled >= 3) break;
  }
  fit.solves += solver.solves;
  return fit;
}

std::vector<std::size_t> select_terms(const Basis& basis, const std::vector<double>& u,
                                      const std::vector<double>& targets, std::size_t budget, const FitOptions& options,
                                      const std::string& label, const std::vector<poly::Variable>& inputs) {
  std::vector<std::size_t> kept(basis.size());
  for (std::size_t j = 0; j < kept.size(); ++j) kept[j] = j;
  if (budget == 0 || budget >= basis.size()) return kept;
  check_problem(basis, u, targets, options, label, inputs);
  StreamingQR full = accumulate(basis, u, targets, {}, nullptr);
  full.solve(options.rank_tolerance, column_names(basis, inputs)); // same checks as a full fit
  const int n = int(basis.size());
  const std::vector<double>& R = full.r_factor();
  const std::vector<double>& z = full.qtb();
  while (kept.size() > budget) {
    const int s = int(kept.size());
    // min ||R_S c − z||: the columns S of R as an n × s problem (n rows, column-major).
    std::vector<double> block(std::size_t(n) * s), rhs(z.begin(), z.begin() + n);
    for (int c = 0; c < s; ++c)
      for (int i = 0; i < n; ++i) block[std::size_t(c) * n + i] = R[std::size_t(i) * n + kept[c]];
    StreamingQR sub(s, 1);
    sub.add_rows(block.data(), rhs.data(), n);
    const std::vector<double> coef = sub.solve(options.rank_tolerance * 1e-3);
    // Removing term j raises the RSS by c_j² / [(RᵀR)⁻¹]_jj; [(RᵀR)⁻¹]_jj = |row j of R⁻¹|².
    const std::vector<double>& Rs = sub.r_factor();
    std::vector<double> inv(std::size_t(s) * s, 0.0); // R⁻¹, row-major, upper triangular
    for (int col = 0; col < s; ++col) {
      for (int i = col; i >= 0; --i) {
        double acc = i == col ? 1.0 : 0.0;
        for (int l = i + 1; l <= col; ++l) acc -= Rs[std::size_t(i) * s + l] * inv[std::size_t(l) * s + col];
        inv[std::size_t(i) * s + col] = acc / Rs[std::size_t(i) * s + i];
      }
    }
    std::vector<std::pair<double, int>> cost(s);
    for (int j = 0; j < s; ++j) {
      double d = 0.0;
      for (int l = j; l < s; ++l) d += inv[std::size_t(j) * s + l] * inv[std::size_t(j) * s + l];
      cost[j] = {coef[j] * coef[j] / d, j};
    }
    // Drop several terms per step while far from the budget (the ranking barely changes), one
    // at a time near it.
    const std::size_t drop = std::max<std::size_t>(1, (kept.size() - budget) / 8);
    std::partial_sort(cost.begin(), cost.begin() + drop, cost.end());
    std::vector<bool> remove(s, false);
    for (std::size_t k = 0; k < drop; ++k) remove[cost[k].second] = true;
    std::vector<std::size_t> next;
    for (int j = 0; j < s; ++j)
      if (!remove[j]) next.push_back(kept[j]);
    kept.swap(next);
  }
  return kept;
}

FitResult fit_system(const poly::PolySystem& model, const SampleSet& training, const FitOptions& options,
                     const std::vector<std::vector<double>>* warm_start) {
  const int V = int(model.inputs.size());
  if (V < 1) throw std::invalid_argument("fit: the model '" + model.name + "' has no inputs");
  for (const std::string& name : options.outputs) {
    bool found = false;
    for (const auto& o : model.outputs) found |= o.name == name;
    if (!found) throw std::invalid_argument("fit: the model '" + model.name + "' has no output '" + name + "'");
  }
  const std::vector<double> u = normalized_inputs(model, training);
  const std::size_t m = training.size();

  FitResult result;
  result.system = model;
  result.training_samples = m;
  result.outputs.resize(model.outputs.size());
  result.basis_coefficients.resize(model.outputs.size());
  std::vector<std::exception_ptr> errors(model.outputs.size());

  auto fit_one = [&](std::size_t k) {
    const poly::Output& out = model.outputs[k];
    OutputFit& report = result.outputs[k];
    report.name = out.name;
    const int column = training.output_index(out.name);
    const bool wanted = options.outputs.empty() ||
                        std::find(options.outputs.begin(), options.outputs.end(), out.name) != options.outputs.end();
    if (!wanted || column < 0) {
      report.terms = out.terms.size();
      report.note = column < 0 ? "not sampled: kept the model's terms" : "kept the model's terms";
      if (column < 0 && !options.outputs.empty())
        throw std::invalid_argument("fit: the samples have no values for output '" + out.name + "'");
      return;
    }
    Basis basis = options.basis == BasisChoice::Pattern
                      ? pattern_basis(out, V)
                      : full_basis(V, options.degree >= 0 ? options.degree : model.degree,
                                   mirror_parity(out.name, model.inputs));
    // The model's value at each ray; the warm start fits only the correction to it.
    const Basis model_basis = pattern_basis(out, V);
    bool contains = true;
    for (const auto& e : model_basis.monomials)
      contains &= std::find(basis.monomials.begin(), basis.monomials.end(), e) != basis.monomials.end();
    bool corrected = options.warm_start && contains;
    std::vector<double> targets(m);
    {
      poly::PolySystem single;
      single.inputs = model.inputs;
      single.outputs = {out};
      for (std::size_t i = 0; i < m; ++i) {
        double model_value = 0.0;
        if (corrected) poly::evaluate(single, training.input(i), &model_value);
        targets[i] = training.value(i)[column] - model_value;
      }
    }
    if (options.term_budget > 0 && options.term_budget < basis.size()) {
      // Select on the values themselves: a correction to the model would bring back the model's
      // dropped terms.
      for (std::size_t i = 0; i < m; ++i) targets[i] = training.value(i)[column];
      corrected = false;
      const std::vector<std::size_t> keep = select_terms(basis, u, targets, options.term_budget, options, out.name,
                                                         model.inputs);
      Basis reduced;
      reduced.variables = V;
      for (std::size_t j : keep) reduced.monomials.push_back(basis.monomials[j]);
      basis = reduced;
    }
    if (options.functions == BasisFunctions::Legendre) {
      if (legendre_closed(basis)) basis.functions = BasisFunctions::Legendre;
      else report.note = "monomial basis (the pattern is not closed under lowering exponents by two)";
    }
    const std::vector<double>* start = warm_start && options.term_budget == 0 && k < warm_start->size() &&
                                               (*warm_start)[k].size() == basis.size()
                                           ? &(*warm_start)[k]
                                           : nullptr;
    const BasisFit bf = fit_basis(basis, u, targets, options.norm, options, out.name, model.inputs, start);
    result.basis_coefficients[k] = bf.coefficients;
    const std::vector<double> mono = to_monomial_coefficients(basis, bf.coefficients);
    // Assemble the output in graded order: the fitted monomials, plus the model's where the
    // correction was fitted.
    std::vector<poly::Term> terms;
    for (std::size_t j = 0; j < basis.size(); ++j) terms.push_back({basis.monomials[j], mono[j]});
    if (corrected)
      for (const poly::Term& t : out.terms)
        for (poly::Term& f : terms)
          if (f.exponents == t.exponents) f.coefficient += t.coefficient;
    poly::Output fitted{out.name, {}};
    std::sort(terms.begin(), terms.end(),
              [&](const poly::Term& a, const poly::Term& b) { return graded_less(a.exponents, b.exponents, V); });
    for (const poly::Term& t : terms)
      if (t.coefficient != 0.0) fitted.terms.push_back(t);
    result.system.outputs[k] = fitted;
    report.fitted = true;
    report.basis_size = basis.size();
    report.terms = fitted.terms.size();
    report.train_max = bf.train_max;
    report.train_rms = bf.train_rms;
    report.lower_bound = bf.lower_bound;
    report.solves = bf.solves;
    report.independence = bf.independence;
  };

  const int threads = std::max(1, std::min<int>(options.threads, int(model.outputs.size())));
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t k; (k = next++) < model.outputs.size();) {
      try {
        fit_one(k);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
  };
  if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  int degree = model.degree;
  for (const auto& o : result.system.outputs)
    for (const auto& t : o.terms) {
      int d = 0;
      for (int v = 0; v < V; ++v) d += t.exponents[v];
      degree = std::max(degree, d);
    }
  result.system.degree = degree;
  return result;
}

FitResult fit_exchange(const poly::PolySystem& model, SampleSet training, const SampleSet& pool,
                       const FitOptions& options, const ExchangeOptions& exchange, ExchangeReport* report) {
  ExchangeReport rep;
  FitResult result = fit_system(model, training, options);
  if (options.norm != Norm::Minimax || pool.size() == 0) {
    if (report) *report = rep;
    return result;
  }
  if (pool.input_names != training.input_names || pool.output_names != training.output_names)
    throw std::invalid_argument("fit: the pool's inputs and outputs differ from the training set's");
  // Sample column of each fitted output, and its training maximum.
  std::vector<int> column(model.outputs.size(), -1);
  for (std::size_t k = 0; k < model.outputs.size(); ++k)
    if (result.outputs[k].fitted) column[k] = pool.output_index(model.outputs[k].name);
  const auto t0 = std::chrono::steady_clock::now();
  for (int round = 0;; ++round) {
    const std::size_t budget = exchange.max_added ? exchange.max_added : std::max<std::size_t>(1, training.size() / 20);
    std::vector<std::pair<double, std::size_t>> worst; // (error / training max, pool row)
    std::vector<double> out(model.outputs.size());
    std::vector<double> output_excess(model.outputs.size(), 0.0);
    double excess = 0.0;
    for (std::size_t i = 0; i < pool.size(); ++i) {
      poly::evaluate(result.system, pool.input(i), out.data());
      double score = 0.0;
      for (std::size_t k = 0; k < model.outputs.size(); ++k) {
        if (column[k] < 0) continue;
        const double e = std::abs(out[k] - pool.value(i)[column[k]]);
        const double ref = result.outputs[k].train_max;
        const double s = ref > 0 ? e / ref : (e > 0 ? HUGE_VAL : 0.0);
        output_excess[k] = std::max(output_excess[k], s);
        score = std::max(score, s);
      }
      excess = std::max(excess, score);
      if (score > 1.0 + exchange.tolerance) worst.push_back({score, i});
    }
    rep.pool_max.push_back(excess);
    if (options.progress) {
      int solves = 0;
      for (const OutputFit& f : result.outputs) solves += f.solves;
      char line[200];
      std::snprintf(line, sizeof line,
                    "fit: %s: exchange round %d: pool max / training max %.4f (%zu pool rays over; %d solves), %.1f s",
                    model.name.c_str(), round, excess, worst.size(), solves,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      options.progress(line);
    }
    if (worst.empty() || round == exchange.rounds) break;
    const std::size_t take = std::min(budget, worst.size());
    std::partial_sort(worst.begin(), worst.begin() + take, worst.end(), [](const auto& a, const auto& b) {
      return a.first > b.first || (a.first == b.first && a.second < b.second);
    });
    for (std::size_t t = 0; t < take; ++t) training.append(pool.input(worst[t].second), pool.value(worst[t].second));
    rep.added += take;
    ++rep.rounds;
    const std::vector<std::vector<double>> start = result.basis_coefficients;
    std::vector<double> bounds;
    for (const OutputFit& f : result.outputs) bounds.push_back(f.lower_bound);
    // Refit only the outputs the pool still finds worse than their training maximum: the others'
    // fits stand (the rays added are within the tolerance for them).
    FitOptions refit = options;
    refit.outputs.clear();
    for (std::size_t k = 0; k < model.outputs.size(); ++k)
      if (column[k] >= 0 && (exchange.refit_all || output_excess[k] > 1.0 + exchange.tolerance))
        refit.outputs.push_back(model.outputs[k].name);
    FitResult next = fit_system(model, training, refit, &start);
    for (std::size_t k = 0; k < model.outputs.size(); ++k)
      if (column[k] >= 0 && !next.outputs[k].fitted) {
        next.system.outputs[k] = result.system.outputs[k];
        next.outputs[k] = result.outputs[k];
        next.basis_coefficients[k] = result.basis_coefficients[k];
      }
    next.system.degree = result.system.degree;
    for (const auto& o : next.system.outputs)
      for (const auto& t : o.terms) {
        int d = 0;
        for (std::size_t v = 0; v < model.inputs.size(); ++v) d += t.exponents[v];
        next.system.degree = std::max(next.system.degree, d);
      }
    result = std::move(next);
    // The training set only grew, so an earlier bound still holds (a warm start's is weaker).
    for (std::size_t k = 0; k < bounds.size(); ++k)
      result.outputs[k].lower_bound = std::max(result.outputs[k].lower_bound, bounds[k]);
  }
  if (report) *report = rep;
  return result;
}

} // namespace polyc::fit
