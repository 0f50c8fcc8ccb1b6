// Truncated composition by a depth-first walk over the monomials of the outer map: each needed
// power product is one truncated Tps product of its parent, and at most N + 1 are alive at once.
#include "compiler/poly/tps_system.h"

#include <functional>

namespace polyc::poly {
namespace {

int first_variable(const Exponents& e) {
  int v = 0;
  while (e[v] == 0) ++v;
  return v;
}

std::vector<Tps> compose_all(const std::vector<const Tps*>& outer, const std::vector<Tps>& inner) {
  std::vector<Tps> result;
  if (outer.empty()) return result;
  if (inner.empty()) throw TpsError("compose: the inner map has no outputs");
  std::shared_ptr<const MonomialTable> inner_table;
  for (const Tps& f : inner) {
    if (!f.has_table()) continue;
    if (inner_table && inner_table != f.table()) throw TpsError("compose: the inner series have mismatched (V, N)");
    inner_table = f.table();
  }
  if (!inner_table) throw TpsError("compose: the inner map has no series with a table");
  std::shared_ptr<const MonomialTable> outer_table;
  for (const Tps* g : outer) {
    if (!g->has_table()) continue;
    if (outer_table && outer_table != g->table()) throw TpsError("compose: the outer series have mismatched (V, N)");
    outer_table = g->table();
  }
  for (const Tps* g : outer) {
    Tps r(inner_table);
    r.coefficients()[0] = g->constant_term();
    result.push_back(std::move(r));
  }
  if (!outer_table) return result;
  const MonomialTable& t = *outer_table;
  if (static_cast<std::size_t>(t.variables()) != inner.size())
    throw TpsError("compose: the outer map has " + std::to_string(t.variables()) + " variables but the inner map has " +
                   std::to_string(inner.size()) + " outputs");

  // Monomials to visit: those with a nonzero outer coefficient, and their ancestors.
  bool nilpotent = true; // inner without constant parts: products beyond degree N vanish
  for (const Tps& f : inner) nilpotent = nilpotent && f.constant_term() == 0.0;
  const int N = inner_table->degree();
  std::vector<char> needed(t.size(), 0);
  for (std::size_t m = 1; m < t.size(); ++m) {
    if (nilpotent && t.total_degree(m) > N) continue;
    for (const Tps* g : outer)
      if (g->has_table() && g->coefficients()[m] != 0.0) needed[m] = 1;
  }
  for (std::size_t m = t.size() - 1; m >= 1; --m)
    if (needed[m]) needed[t.lower(m, first_variable(t.exponents(m)))] = 1;

  std::vector<Tps> lifted(inner.size());
  for (std::size_t v = 0; v < inner.size(); ++v)
    lifted[v] = inner[v].has_table() ? inner[v] : inner[v] + Tps(inner_table);

  std::function<void(std::size_t, const Tps&)> visit = [&](std::size_t m, const Tps& power) {
    const int last = m == 0 ? t.variables() - 1 : first_variable(t.exponents(m));
    for (int v = 0; v <= last; ++v) {
      const std::ptrdiff_t child = t.raise(m, v);
      if (child < 0 || !needed[child]) continue;
      Tps child_power = m == 0 ? lifted[v] : power * lifted[v];
      for (std::size_t k = 0; k < outer.size(); ++k) {
        const double c = outer[k]->coefficient(static_cast<std::size_t>(child));
        if (c == 0.0) continue;
        auto& out = result[k].coefficients();
        const auto& p = child_power.coefficients();
        for (std::size_t i = 0; i < out.size(); ++i)
          if (p[i] != 0.0) out[i] += c * p[i];
      }
      visit(static_cast<std::size_t>(child), child_power);
    }
  };
  visit(0, Tps(1.0));
  return result;
}

} // namespace

TpsSystem TpsSystem::identity(int variables, int degree) {
  auto table = MonomialTable::get(variables, degree);
  std::vector<Tps> outputs;
  for (int v = 0; v < variables; ++v) outputs.push_back(Tps::variable(table, v));
  return TpsSystem(std::move(outputs));
}

int TpsSystem::variables() const {
  for (const Tps& o : outputs_)
    if (o.has_table()) return o.variables();
  return 0;
}

int TpsSystem::degree() const {
  for (const Tps& o : outputs_)
    if (o.has_table()) return o.degree();
  return 0;
}

TpsSystem TpsSystem::compose(const TpsSystem& inner) const {
  std::vector<const Tps*> outer;
  for (const Tps& o : outputs_) outer.push_back(&o);
  return TpsSystem(compose_all(outer, inner.outputs()));
}

TpsSystem TpsSystem::truncated(int n) const {
  std::vector<Tps> out;
  for (const Tps& o : outputs_) out.push_back(o.truncated(n));
  return TpsSystem(std::move(out));
}

std::vector<std::vector<double>> TpsSystem::linear_part() const {
  const int V = variables();
  std::vector<std::vector<double>> m(outputs_.size(), std::vector<double>(V, 0.0));
  for (std::size_t k = 0; k < outputs_.size(); ++k)
    for (int v = 0; v < V; ++v) {
      Exponents e{};
      e[v] = 1;
      m[k][v] = outputs_[k].coefficient(e);
    }
  return m;
}

std::vector<double> TpsSystem::constant_part() const {
  std::vector<double> c;
  for (const Tps& o : outputs_) c.push_back(o.constant_term());
  return c;
}

Tps compose(const Tps& g, const std::vector<Tps>& inner) { return compose_all({&g}, inner).front(); }

} // namespace polyc::poly
