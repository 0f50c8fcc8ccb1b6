// Orthogonal matching pursuit per FLOP on the compressed least-squares problems of all outputs.
//
// Each output's full candidate design A (m rays × n monomials) is reduced once by the streaming
// QR to (R, Qᵀb): min ‖A_S c − b‖² = ‖R_S c − Qᵀb‖² + rss for every subset S, so the pursuit
// works on n × n matrices instead of m × n. The pursuit keeps each output's remaining candidate
// columns orthogonalized against its chosen ones (modified Gram–Schmidt), so a candidate's gain
// is exact: the drop in the residual sum of squares if it were added now, (w_j·r)² / ‖w_j‖².
#include "compiler/fit/select.h"

#include "compiler/fit/cost.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <set>
#include <stdexcept>
#include <thread>
#include <tuple>

namespace polyc::fit {
namespace {

constexpr int kBlockRows = 256;
// A candidate closer than this (relative) to the span of the chosen ones is left out for good:
// the minimax refit in plain monomials must stay well determined.
constexpr double kDependent = 1e-8;
// A gain below this fraction of the target's sum of squares is rounding noise (exact recovery).
constexpr double kNoise = 1e-26;
// A kept term whose part of the fit (|c_j| ‖A_j‖) is below this fraction of ‖b‖ is dropped.
constexpr double kNegligible = 1e-10;

int degree_of(const poly::Exponents& e, int V) {
  int d = 0;
  for (int v = 0; v < V; ++v) d += e[v];
  return d;
}

bool wanted(const FitOptions& options, const std::string& name) {
  return options.outputs.empty() ||
         std::find(options.outputs.begin(), options.outputs.end(), name) != options.outputs.end();
}

// One output's compressed problem and the state of its pursuit.
struct Pursuit {
  std::size_t output = 0; // index in the system
  int column = -1;        // in the samples
  Basis basis;
  int n = 0;
  std::vector<double> R, z; // R row-major n × n (from the QR), z = Qᵀb
  double rss_outside = 0;   // the part of ‖b‖² no combination of the candidates reaches
  double total = 0;         // ‖b‖²
  double weight = 1;
  std::vector<double> w;    // column-major n × n: candidate columns orthogonalized against the chosen
  std::vector<double> r;    // residual in the compressed space
  std::vector<double> gain; // per candidate, the drop in the RSS if added now
  std::vector<char> out;    // chosen or excluded
  std::vector<int> chosen;
  std::size_t limit = 0; // terms at most

  void refresh_gains() {
    for (int j = 0; j < n; ++j) {
      if (out[j]) continue;
      const double* wj = w.data() + std::size_t(j) * n;
      double dot = 0, norm2 = 0;
      for (int i = 0; i < n; ++i) {
        dot += wj[i] * r[i];
        norm2 += wj[i] * wj[i];
      }
      double a2 = 0; // ‖a_j‖² = ‖column j of R‖²
      for (int i = 0; i <= j; ++i) a2 += R[std::size_t(i) * n + j] * R[std::size_t(i) * n + j];
      if (!(norm2 > kDependent * kDependent * a2)) {
        out[j] = 1;
        gain[j] = 0;
        continue;
      }
      gain[j] = dot * dot / norm2;
    }
  }

  void choose(int j) {
    double* q = w.data() + std::size_t(j) * n;
    double norm2 = 0;
    for (int i = 0; i < n; ++i) norm2 += q[i] * q[i];
    const double inv = 1.0 / std::sqrt(norm2);
    for (int i = 0; i < n; ++i) q[i] *= inv;
    out[j] = 1;
    chosen.push_back(j);
    auto project = [&](double* v) {
      double dot = 0;
      for (int i = 0; i < n; ++i) dot += q[i] * v[i];
      for (int i = 0; i < n; ++i) v[i] -= dot * q[i];
    };
    project(r.data());
    for (int k = 0; k < n; ++k)
      if (!out[k]) project(w.data() + std::size_t(k) * n);
    if (chosen.size() >= limit) std::fill(out.begin(), out.end(), char(1));
    refresh_gains();
  }
};

// The QR of the full monomial design over the training rays, once for the outputs that share
// a basis (x and stop1_x, y and stop1_y): one right-hand side each.
void compress(const std::vector<Pursuit*>& group, const std::vector<double>& u, const SampleSet& training) {
  const Basis& basis = group.front()->basis;
  const int V = basis.variables, n = int(basis.size()), q = int(group.size());
  const std::size_t m = training.size();
  StreamingQR qr(n, q);
  std::vector<double> block(std::size_t(kBlockRows) * n), rhs(std::size_t(kBlockRows) * q), row(n),
      scratch(std::size_t(V) * (poly::kMaxDegree + 1));
  for (Pursuit* p : group) p->total = 0;
  for (std::size_t start = 0; start < m; start += kBlockRows) {
    const int k = int(std::min<std::size_t>(kBlockRows, m - start));
    for (int i = 0; i < k; ++i) {
      evaluate_basis(basis, u.data() + (start + i) * V, scratch.data(), row.data());
      for (int j = 0; j < n; ++j) block[std::size_t(j) * k + i] = row[j];
      for (int c = 0; c < q; ++c) {
        const double b = training.value(start + i)[group[c]->column];
        rhs[std::size_t(c) * k + i] = b;
        group[c]->total += b * b;
      }
    }
    qr.add_rows(block.data(), rhs.data(), k);
  }
  for (int c = 0; c < q; ++c) {
    Pursuit& p = *group[c];
    p.R = qr.r_factor();
    p.z.assign(qr.qtb().begin() + std::size_t(c) * n, qr.qtb().begin() + std::size_t(c + 1) * n);
    p.rss_outside = qr.residual_sum_of_squares(c);
    p.w.assign(std::size_t(n) * n, 0.0);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i <= j; ++i) p.w[std::size_t(j) * n + i] = p.R[std::size_t(i) * n + j];
    p.r = p.z;
    p.gain.assign(n, 0.0);
    p.out.assign(n, 0);
  }
}

// Nodes the monomial tree needs to reach e from what is placed (cost.cpp's rule: a placed
// divisor, else the chain through the last variable), without placing them.
std::size_t tree_nodes(const poly::Exponents& e, int V, const std::set<poly::Exponents>& placed) {
  if (degree_of(e, V) <= 1 || placed.count(e)) return 0;
  for (int v = 0; v < V; ++v) {
    if (!e[v]) continue;
    poly::Exponents p = e;
    --p[v];
    if (placed.count(p) || degree_of(p, V) <= 1) return 1;
  }
  for (int v = V - 1; v >= 0; --v)
    if (e[v]) {
      poly::Exponents p = e;
      --p[v];
      return 1 + tree_nodes(p, V, placed);
    }
  return 1;
}

void place(const poly::Exponents& e, int V, std::set<poly::Exponents>& placed) {
  if (degree_of(e, V) <= 1 || placed.count(e)) return;
  bool found = false;
  for (int v = 0; v < V && !found; ++v) {
    if (!e[v]) continue;
    poly::Exponents p = e;
    --p[v];
    found = placed.count(p) || degree_of(p, V) <= 1;
  }
  if (!found)
    for (int v = V - 1; v >= 0; --v)
      if (e[v]) {
        poly::Exponents p = e;
        --p[v];
        place(p, V, placed);
        break;
      }
  placed.insert(e);
}

poly::PolySystem linear_shape(const poly::PolySystem& model, const FitOptions& options) {
  const int V = int(model.inputs.size());
  poly::PolySystem s = model;
  for (poly::Output& o : s.outputs) {
    if (!wanted(options, o.name)) continue;
    o.terms.clear();
    const Basis b = full_basis(V, 1, mirror_parity(o.name, model.inputs));
    for (const auto& e : b.monomials) o.terms.push_back({e, 1.0});
  }
  return s;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

} // namespace

double default_weight(const std::string& output) {
  const bool position = output == "x" || output == "y" ||
                        (output.size() > 2 && (output.ends_with("_x") || output.ends_with("_y")));
  return position ? 1.0 : 1e2; // mm²; dimensionless outputs: an error of 1e-4 weighs as 1 µm
}

std::size_t minimum_flops(const poly::PolySystem& model, const FitOptions& options) {
  return cost_of(linear_shape(model, options)).flops;
}

poly::PolySystem select_sparse(const poly::PolySystem& model, const SampleSet& training, const FitOptions& options,
                               const SparseOptions& sparse, SparseReport* report) {
  const auto& progress = options.progress;
  const auto t0 = std::chrono::steady_clock::now();
  const int V = int(model.inputs.size());
  if (V < 1) throw std::invalid_argument("fit: the model '" + model.name + "' has no inputs");
  if (sparse.degree < 1 || sparse.degree > poly::kMaxDegree)
    throw std::invalid_argument("fit: sparse degree " + std::to_string(sparse.degree) + " is outside 1.." +
                                std::to_string(poly::kMaxDegree));
  if (!sparse.weights.empty() && sparse.weights.size() != model.outputs.size())
    throw std::invalid_argument("fit: " + std::to_string(sparse.weights.size()) + " output weights for " +
                                std::to_string(model.outputs.size()) + " outputs");
  const std::size_t least = minimum_flops(model, options);
  if (sparse.flop_budget < least)
    throw FitError("fit: a budget of " + std::to_string(sparse.flop_budget) + " FLOPs per ray cannot hold '" +
                   model.name + "': its normalization and the linear terms of its " +
                   std::to_string(model.outputs.size()) + " outputs alone cost " + std::to_string(least) +
                   " (give --fit-flops at least " + std::to_string(least) + "; the Taylor system costs " +
                   std::to_string(cost_of(model).flops) + ")");
  const std::vector<double> u = normalized_inputs(model, training);
  const std::size_t m = training.size();
  const std::size_t per_term = std::size_t(std::max(1.0, options.min_samples_per_term));

  std::vector<Pursuit> pursuits;
  for (std::size_t k = 0; k < model.outputs.size(); ++k) {
    const poly::Output& out = model.outputs[k];
    if (!wanted(options, out.name)) continue;
    Pursuit p;
    p.output = k;
    p.column = training.output_index(out.name);
    if (p.column < 0) throw std::invalid_argument("fit: the samples have no values for output '" + out.name + "'");
    p.basis = full_basis(V, sparse.degree, mirror_parity(out.name, model.inputs));
    p.basis.functions = BasisFunctions::Monomial; // the selection is about monomials: their FLOPs
    p.n = int(p.basis.size());
    p.limit = std::min<std::size_t>(p.basis.size(), m / per_term);
    if (sparse.max_terms > 0) p.limit = std::min(p.limit, sparse.max_terms);
    if (p.limit < 1)
      throw FitError("fit: too few rays for output '" + out.name + "': " + std::to_string(m) +
                     " training rays (at least " + std::to_string(per_term) + " per term needed)");
    for (std::size_t i = 0; i < m; ++i)
      if (!std::isfinite(training.value(i)[p.column]))
        throw FitError("fit: the exact value of output '" + out.name + "' is not finite at training ray " +
                       std::to_string(i));
    pursuits.push_back(std::move(p));
  }
  for (std::size_t i = 0; i < u.size(); ++i)
    if (!std::isfinite(u[i])) throw FitError("fit: training ray " + std::to_string(i / V) + " has a non-finite input");

  // The QR of each output's full design: the expensive part, once per basis (outputs of the same
  // mirror parity share it), the bases in parallel.
  {
    std::vector<std::vector<Pursuit*>> groups;
    for (Pursuit& p : pursuits) {
      bool joined = false;
      for (auto& g : groups)
        if (!joined && g.front()->basis.monomials == p.basis.monomials) {
          g.push_back(&p);
          joined = true;
        }
      if (!joined) groups.push_back({&p});
    }
    std::vector<std::exception_ptr> errors(groups.size());
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
      for (std::size_t k; (k = next++) < groups.size();) try {
          compress(groups[k], u, training);
        } catch (...) {
          errors[k] = std::current_exception();
        }
    };
    const int threads = std::max(1, std::min<int>(options.threads, int(groups.size())));
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);
  }
  std::size_t candidates = 0;
  for (Pursuit& p : pursuits) {
    candidates += p.basis.size();
    if (!sparse.weights.empty()) p.weight = sparse.weights[p.output];
    else p.weight = default_weight(model.outputs[p.output].name);
    p.refresh_gains();
  }
  if (progress)
    progress("fit: " + model.name + ": " + std::to_string(candidates) + " candidate terms to degree " +
             std::to_string(sparse.degree) + " over " + std::to_string(pursuits.size()) + " outputs compressed in " +
             fmt(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()) + " s");

  // The greedy pursuit over all outputs at once, by weighted gain per FLOP.
  poly::PolySystem shape = model; // the chosen monomials (coefficient 1), for the exact cost
  for (Pursuit& p : pursuits) shape.outputs[p.output].terms.clear();
  std::set<poly::Exponents> placed;
  for (const auto& o : shape.outputs)
    for (const auto& t : o.terms) place(t.exponents, V, placed);
  std::size_t flops = cost_of(shape).flops;
  for (;;) {
    // Rank every open candidate; take the best one whose exact cost fits.
    std::vector<std::tuple<double, std::size_t, int>> ranked; // (−score, pursuit, candidate)
    for (std::size_t k = 0; k < pursuits.size(); ++k) {
      const Pursuit& p = pursuits[k];
      for (int j = 0; j < p.n; ++j) {
        if (p.out[j] || !(p.gain[j] > kNoise * p.total)) continue;
        const poly::Exponents& e = p.basis.monomials[j];
        const std::size_t c = (degree_of(e, V) > 0 ? 2 : 0) + tree_nodes(e, V, placed);
        if (flops + c > sparse.flop_budget) continue; // the tree may share more; cost_of decides below
        ranked.emplace_back(-p.weight * p.gain[j] / double(std::max<std::size_t>(c, 1)), k, j);
      }
    }
    if (ranked.empty()) break;
    std::sort(ranked.begin(), ranked.end());
    bool taken = false;
    for (const auto& [score, k, j] : ranked) {
      Pursuit& p = pursuits[k];
      const poly::Exponents& e = p.basis.monomials[j];
      auto& terms = shape.outputs[p.output].terms;
      terms.push_back({e, 1.0});
      const std::size_t f = cost_of(shape).flops;
      if (f > sparse.flop_budget) {
        terms.pop_back();
        continue;
      }
      flops = f;
      place(e, V, placed);
      p.choose(j);
      taken = true;
      break;
    }
    if (!taken) break;
  }

  // Least-squares coefficients of the chosen terms from the compressed problem.
  poly::PolySystem result = model;
  SparseReport rep;
  rep.candidates = candidates;
  rep.terms.assign(model.outputs.size(), 0);
  rep.relative_rms.assign(model.outputs.size(), 0.0);
  for (std::size_t k = 0; k < model.outputs.size(); ++k) rep.terms[k] = model.outputs[k].terms.size();
  for (Pursuit& p : pursuits) {
    std::vector<int> S = p.chosen;
    std::sort(S.begin(), S.end());
    const int n = p.n;
    poly::Output& out = result.outputs[p.output];
    out.terms.clear();
    // Solve on the chosen columns; drop the terms whose contribution is rounding noise (a cheap
    // term the pursuit took before the expensive one that explains the data exactly) and solve again.
    for (int pass = 0; pass < 2 && !S.empty(); ++pass) {
      const int s = int(S.size());
      std::vector<double> block(std::size_t(n) * s), rhs = p.z;
      for (int c = 0; c < s; ++c)
        for (int i = 0; i < n; ++i) block[std::size_t(c) * n + i] = p.R[std::size_t(i) * n + S[c]];
      std::vector<double> a2(s, 0.0); // ‖A_j‖² (add_rows overwrites the block)
      for (int t = 0; t < s; ++t)
        for (int i = 0; i < n; ++i) a2[t] += block[std::size_t(t) * n + i] * block[std::size_t(t) * n + i];
      StreamingQR sub(s, 1);
      sub.add_rows(block.data(), rhs.data(), n);
      const std::vector<double> c = sub.solve(options.rank_tolerance * 1e-3);
      std::vector<int> kept;
      for (int t = 0; t < s; ++t)
        if (c[t] * c[t] * a2[t] > kNegligible * kNegligible * p.total) kept.push_back(S[t]);
      if (pass == 1 || kept.size() == S.size()) {
        for (int t = 0; t < s; ++t)
          if (c[t] != 0.0) out.terms.push_back({p.basis.monomials[S[t]], c[t]});
        rep.relative_rms[p.output] = p.total > 0 ? std::sqrt((sub.residual_sum_of_squares() + p.rss_outside) / p.total)
                                                 : 0.0;
        break;
      }
      S = kept;
    }
    std::sort(out.terms.begin(), out.terms.end(),
              [V](const poly::Term& a, const poly::Term& b) { return graded_less(a.exponents, b.exponents, V); });
    rep.terms[p.output] = out.terms.size();
  }
  int degree = 0;
  for (const auto& o : result.outputs)
    for (const auto& t : o.terms) degree = std::max(degree, degree_of(t.exponents, V));
  result.degree = std::max(1, degree);
  rep.flops = cost_of(result).flops;
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (progress) {
    std::string line = "fit: " + model.name + ": kept";
    for (const Pursuit& p : pursuits)
      line += " " + model.outputs[p.output].name + " " + std::to_string(rep.terms[p.output]) + "/" +
              std::to_string(p.basis.size());
    progress(line + " terms, " + std::to_string(rep.flops) + " of " + std::to_string(sparse.flop_budget) +
             " FLOPs per ray, in " + fmt(rep.seconds) + " s");
  }
  if (report) *report = rep;
  return result;
}

} // namespace polyc::fit
