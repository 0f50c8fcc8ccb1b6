// Construction of the graded monomial tables and their index arithmetic.
#include "compiler/poly/monomials.h"

#include "compiler/poly/tps.h"

#include <map>
#include <mutex>
#include <string>

namespace polyc::poly {
namespace {

// Product tables above this many monomial pairs would cost more memory than they save time;
// larger (V, N) fall back to rank arithmetic.
constexpr std::size_t kMaxTabulatedPairs = std::size_t(1) << 23;

// Enumerate the monomials of total degree exactly d in variables v..V-1, lexicographically with
// the lowest variable most significant (larger exponent first).
void enumerate(int v, int variables, int remaining, Exponents& e, std::vector<Exponents>& out) {
  if (v == variables - 1) {
    e[v] = static_cast<std::uint8_t>(remaining);
    out.push_back(e);
    e[v] = 0;
    return;
  }
  for (int k = remaining; k >= 0; --k) {
    e[v] = static_cast<std::uint8_t>(k);
    enumerate(v + 1, variables, remaining - k, e, out);
  }
  e[v] = 0;
}

} // namespace

MonomialTable::MonomialTable(int variables, int degree) : variables_(variables), degree_(degree) {
  if (variables < 1 || variables > kMaxVariables)
    throw TpsError("Tps: variable count " + std::to_string(variables) + " out of range 1.." +
                   std::to_string(kMaxVariables));
  if (degree < 0 || degree > kMaxDegree)
    throw TpsError("Tps: degree " + std::to_string(degree) + " out of range 0.." + std::to_string(kMaxDegree));
  const int V = variables, N = degree;

  // count_[v][d] = C(d + V-v-1, V-v-1): monomials of degree exactly d in variables v..V-1.
  count_.assign(V + 1, std::vector<std::size_t>(N + 1, 0));
  for (int d = 0; d <= N; ++d) count_[V][d] = d == 0 ? 1 : 0;
  for (int v = V - 1; v >= 0; --v)
    for (int d = 0; d <= N; ++d)
      for (int k = 0; k <= d; ++k) count_[v][d] += count_[v + 1][d - k];

  cum_.assign(V + 1, std::vector<std::size_t>(N + 2, 0));
  for (int v = 0; v <= V; ++v)
    for (int m = 1; m <= N + 1; ++m) cum_[v][m] = cum_[v][m - 1] + count_[v][m - 1];

  block_begin_.assign(N + 2, 0);
  Exponents e{};
  for (int d = 0; d <= N; ++d) {
    block_begin_[d] = exponents_.size();
    enumerate(0, V, d, e, exponents_);
  }
  block_begin_[N + 1] = exponents_.size();
  degree_of_.resize(exponents_.size());
  for (int d = 0; d <= N; ++d)
    for (std::size_t i = block_begin_[d]; i < block_begin_[d + 1]; ++i) degree_of_[i] = d;

  const std::size_t M = exponents_.size();
  lower_.assign(M * V, -1);
  raise_.assign(M * V, -1);
  for (std::size_t i = 0; i < M; ++i)
    for (int v = 0; v < V; ++v) {
      Exponents f = exponents_[i];
      if (f[v] > 0) {
        --f[v];
        lower_[i * V + v] = index_of(f);
        ++f[v];
      }
      ++f[v];
      raise_[i * V + v] = index_of(f);
    }

  for (int da = 0; da <= N; ++da)
    for (int db = 0; da + db <= N; ++db) product_pairs_ += block_size(da) * block_size(db);

  if (product_pairs_ <= kMaxTabulatedPairs) {
    products_.resize((N + 1) * (N + 1));
    for (int da = 0; da <= N; ++da)
      for (int db = 0; da + db <= N; ++db) {
        auto& table = products_[da * (N + 1) + db];
        const std::size_t na = block_size(da), nb = block_size(db);
        table.resize(na * nb);
        for (std::size_t ia = 0; ia < na; ++ia)
          for (std::size_t ib = 0; ib < nb; ++ib) {
            Exponents s = exponents_[block_begin_[da] + ia];
            const Exponents& t = exponents_[block_begin_[db] + ib];
            for (int v = 0; v < V; ++v) s[v] = static_cast<std::uint8_t>(s[v] + t[v]);
            table[ia * nb + ib] = static_cast<std::uint32_t>(rank_in_block(s, da + db));
          }
      }
  }
}

std::size_t MonomialTable::rank_in_block(const Exponents& e, int d) const {
  // Monomials before e in its block are those with a larger exponent at the first differing
  // variable: for variable v with remaining degree s, that is Σ_{k < s - e_v} count_[v+1][k].
  std::size_t rank = 0;
  int s = d;
  for (int v = 0; v + 1 < variables_; ++v) {
    rank += cum_[v + 1][s - e[v]];
    s -= e[v];
  }
  return rank;
}

std::ptrdiff_t MonomialTable::index_of(const Exponents& e) const {
  int d = 0;
  for (int v = 0; v < variables_; ++v) d += e[v];
  for (int v = variables_; v < kMaxVariables; ++v)
    if (e[v] != 0) return -1;
  if (d > degree_) return -1;
  return static_cast<std::ptrdiff_t>(block_begin_[d] + rank_in_block(e, d));
}

const std::vector<std::uint32_t>& MonomialTable::product(int da, int db) const {
  static const std::vector<std::uint32_t> empty;
  if (products_.empty() || da + db > degree_) return empty;
  return products_[da * (degree_ + 1) + db];
}

std::shared_ptr<const MonomialTable> MonomialTable::get(int variables, int degree) {
  static std::mutex mutex;
  static std::map<std::pair<int, int>, std::shared_ptr<const MonomialTable>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[{variables, degree}];
  if (!slot) {
    try {
      slot = std::make_shared<const MonomialTable>(variables, degree);
    } catch (...) {
      cache.erase({variables, degree});
      throw;
    }
  }
  return slot;
}

} // namespace polyc::poly
