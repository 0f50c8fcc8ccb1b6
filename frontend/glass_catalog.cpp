// The embedded glass catalogs: parsed once from the CSV texts generated at build time
// (frontend/embed_glass.cmake), then looked up by name, by maker and name, or by glass code.
#include "frontend/glass_catalog.h"

#include "frontend/text_util.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>
#include <tuple>

namespace polyc::frontend {

struct EmbeddedGlassCatalog {
  const char* maker;
  const char* csv;
};
extern const EmbeddedGlassCatalog kEmbeddedGlassCatalogs[]; // glass_catalog_data.cpp (generated)
extern const int kEmbeddedGlassCatalogCount;

namespace {

std::vector<std::string_view> split_fields(std::string_view text, char sep) {
  std::vector<std::string_view> f;
  size_t pos = 0;
  while (true) {
    size_t next = text.find(sep, pos);
    f.push_back(text.substr(pos, next == std::string_view::npos ? std::string_view::npos : next - pos));
    if (next == std::string_view::npos) break;
    pos = next + 1;
  }
  return f;
}

[[noreturn]] void bad_row(int row, const std::string& what) {
  throw std::invalid_argument("glass catalog: row " + std::to_string(row) + ": " + what);
}

double number(std::string_view s, int row) {
  auto x = parse_number(s);
  if (!x || !std::isfinite(*x)) bad_row(row, "'" + std::string(s.substr(0, 32)) + "' is not a finite number");
  return *x;
}

// What every glass of a table must satisfy, whatever the formula: a name, nd and Vd a glass can
// have, a wavelength range.
void check_glass(const Glass& g, int row) {
  const Dispersion& d = g.dispersion;
  if (g.name.empty()) bad_row(row, "the glass has no name");
  if (!(d.nd >= 1.0 && d.nd < 4.0)) bad_row(row, "nd must lie in [1, 4)");
  if (!(d.vd > 0.0 && d.vd < 1000.0)) bad_row(row, "Vd must lie in (0, 1000)");
  if (!(d.lambda_min_nm > 0.0 && d.lambda_max_nm > d.lambda_min_nm && d.lambda_max_nm < 1e5))
    bad_row(row, "the wavelength range must satisfy 0 < min < max < 100000 nm");
}

// schott-2017.csv: name,B1,B2,B3,C1,C2,C3,nd,Vd,lambda_min_nm,lambda_max_nm
Glass schott_row(const std::vector<std::string_view>& f, int row) {
  if (f.size() != 11) bad_row(row, "expected 11 fields (name,B1,B2,B3,C1,C2,C3,nd,Vd,lambda_min_nm,lambda_max_nm)");
  double v[10];
  for (int i = 0; i < 10; ++i) v[i] = number(f[size_t(i) + 1], row);
  Glass g;
  g.name = std::string(f[0]);
  g.dispersion.model = Dispersion::Model::Sellmeier;
  g.dispersion.B = {v[0], v[1], v[2]};
  g.dispersion.C = {v[3], v[4], v[5]};
  g.dispersion.nd = v[6];
  g.dispersion.vd = v[7];
  g.dispersion.lambda_min_nm = v[8];
  g.dispersion.lambda_max_nm = v[9];
  check_glass(g, row);
  g.code = glass_code(v[6], v[7]);
  return g;
}

// The makers' tables (lenses/glass/convert_specs.py):
// name,formula,nd,Vd,code,lambda_min_nm,lambda_max_nm,coefficients (refractiveindex.info order)
Glass maker_row(const std::vector<std::string_view>& f, int row) {
  if (f.size() != 8)
    bad_row(row, "expected 8 fields (name,formula,nd,Vd,code,lambda_min_nm,lambda_max_nm,coefficients)");
  Glass g;
  g.name = std::string(f[0]);
  Dispersion& d = g.dispersion;
  d.nd = number(f[2], row);
  d.vd = number(f[3], row);
  const double code = number(f[4], row);
  if (!(code >= 0 && code <= 9999999 && code == std::floor(code)))
    bad_row(row, "the glass code must be an integer 0..9999999");
  g.code = int(code);
  d.lambda_min_nm = number(f[5], row);
  d.lambda_max_nm = number(f[6], row);
  check_glass(g, row);
  std::vector<double> c;
  for (std::string_view w : split_fields(f[7], ' ')) c.push_back(number(w, row));
  const std::string_view formula = f[1];
  if (formula == "2" && c.size() == 7 && c[0] == 0) {
    d.model = Dispersion::Model::Sellmeier; // n² − 1 = Σ Bᵢ λ² / (λ² − Cᵢ)
    d.B = {c[1], c[3], c[5]};
    d.C = {c[2], c[4], c[6]};
  } else if (formula == "3" && c.size() % 2 == 1 && c.size() <= 2 * d.poly_c.size() + 1) {
    d.model = Dispersion::Model::Polynomial; // n² = c₀ + Σ cᵢ λ^eᵢ, eᵢ even
    d.poly_c0 = c[0];
    for (size_t i = 1; i + 1 < c.size(); i += 2) {
      const double e = c[i + 1];
      if (!(std::abs(e) <= 32 && e == 2 * std::floor(e / 2)))
        bad_row(row, "formula 3 needs even integer powers of lambda (|e| <= 32)");
      d.poly_c[i / 2] = c[i];
      d.poly_k[i / 2] = int(e / 2);
    }
  } else {
    bad_row(row, "unsupported formula '" + std::string(formula.substr(0, 16)) +
                     "' (2: Sellmeier with 7 coefficients, the first 0; 3: polynomial with an odd count up to 17)");
  }
  return g;
}

} // namespace

std::vector<Glass> parse_glass_table(std::string_view csv, std::string_view maker) {
  std::vector<Glass> glasses;
  bool header = true;
  for (const TextLine& line : split_lines(csv)) {
    if (line.text.empty() || line.text.front() == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    const auto f = split_fields(line.text, ',');
    Glass g = maker == "SCHOTT" ? schott_row(f, line.number) : maker_row(f, line.number);
    g.maker = std::string(maker);
    glasses.push_back(std::move(g));
  }
  return glasses;
}

namespace {

struct Catalogs {
  std::vector<std::string> makers;
  std::vector<Glass> glasses;                   // all, maker by maker in preference order
  std::vector<std::pair<size_t, size_t>> range; // per maker: [begin, end) in glasses
  std::vector<std::string> keys;                // normalized names, parallel to glasses
};

const Catalogs& catalogs() {
  static const Catalogs all = [] {
    Catalogs c;
    for (int k = 0; k < kEmbeddedGlassCatalogCount; ++k) {
      const EmbeddedGlassCatalog& e = kEmbeddedGlassCatalogs[k];
      const std::string maker = e.maker;
      const size_t begin = c.glasses.size();
      for (Glass& g : parse_glass_table(e.csv, maker)) {
        c.keys.push_back(normalize_glass_name(g.name));
        c.glasses.push_back(std::move(g));
      }
      c.makers.push_back(maker);
      c.range.emplace_back(begin, c.glasses.size());
    }
    return c;
  }();
  return all;
}

// Splits "OHARA:S-BAH11" into the maker's index and the name; -1 without a known maker prefix,
// -2 for a prefix that names no maker.
int split_maker(std::string_view name, std::string_view& rest) {
  rest = name;
  const size_t colon = name.find(':');
  if (colon == std::string_view::npos) return -1;
  const std::string maker = normalize_glass_name(name.substr(0, colon));
  rest = name.substr(colon + 1);
  const Catalogs& c = catalogs();
  for (size_t i = 0; i < c.makers.size(); ++i)
    if (c.makers[i] == maker || (maker == "NIKON" && c.makers[i] == "HIKARI")) return int(i);
  return -2;
}

std::span<const Glass> maker_span(int maker) {
  const Catalogs& c = catalogs();
  if (maker < 0) return c.glasses;
  auto [b, e] = c.range[size_t(maker)];
  return std::span<const Glass>(c.glasses).subspan(b, e - b);
}

// Optimal-string-alignment distance: insertions, deletions, substitutions and swaps of two
// neighbours each cost 1, so the common typo NSF75 is one step from NSF57.
int edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<int>> d(a.size() + 1, std::vector<int>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = int(i);
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = int(j);
  for (size_t i = 1; i <= a.size(); ++i)
    for (size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// How far a catalog name is from the one asked for: the edit distance, except that a legacy
// name is often the modern one with a maker's prefix (LAK9 → N-LAK9, BK7 → N-BK7): those are 0.
int name_distance(std::string_view key, std::string_view n) {
  if (n.size() > key.size() && n.ends_with(key) && n.size() - key.size() <= 2) return 0;
  return edit_distance(key, n);
}

} // namespace

std::string normalize_glass_name(std::string_view name) {
  std::string out;
  for (char c : name)
    if (std::isalnum(static_cast<unsigned char>(c))) out += char(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::span<const std::string> glass_makers() { return catalogs().makers; }
std::span<const Glass> glass_catalog() { return glass_catalog("SCHOTT"); }
std::span<const Glass> all_glasses() { return catalogs().glasses; }

std::span<const Glass> glass_catalog(std::string_view maker) {
  std::string_view rest;
  const int m = split_maker(std::string(maker) + ":", rest);
  return m < 0 ? std::span<const Glass>() : maker_span(m);
}

std::optional<Glass> find_glass(std::string_view name) {
  std::string_view rest;
  const int maker = split_maker(name, rest);
  if (maker == -2) return std::nullopt;
  const std::string key = normalize_glass_name(rest);
  if (key.empty()) return std::nullopt;
  const Catalogs& c = catalogs();
  const auto [b, e] = maker < 0 ? std::pair<size_t, size_t>{0, c.glasses.size()} : c.range[size_t(maker)];
  for (size_t i = b; i < e; ++i)
    if (c.keys[i] == key) return c.glasses[i];
  return std::nullopt;
}

std::string glass_reference(const Glass& g) {
  auto bare = find_glass(g.name);
  if (bare && bare->maker == g.maker) return g.name;
  return g.maker + ":" + g.name;
}

std::vector<std::string> suggest_glasses(std::string_view name, int max) {
  std::string_view rest;
  const int maker = split_maker(name.substr(0, 80), rest);
  const std::string key = normalize_glass_name(rest.substr(0, 64));
  struct Scored {
    int distance, common;
    const Glass* glass;
  };
  std::vector<Scored> scored;
  const Catalogs& c = catalogs();
  for (const Glass& g : maker_span(maker)) {
    const std::string& n = c.keys[size_t(&g - c.glasses.data())]; // normalized once, at load
    // Ties go to the name sharing the most characters (NSF75: N-SF57 before N-SF15).
    int common = 0;
    std::string left = n;
    for (char ch : key)
      if (auto p = left.find(ch); p != std::string::npos) {
        ++common;
        left.erase(p, 1);
      }
    scored.push_back({name_distance(key, n), common, &g});
  }
  std::stable_sort(scored.begin(), scored.end(), [](const Scored& a, const Scored& b) {
    return a.distance != b.distance ? a.distance < b.distance : a.common > b.common;
  });
  std::vector<std::string> out;
  const int limit = std::max<int>(2, int(key.size()) / 2); // beyond that it is a guess
  for (const Scored& s : scored) {
    if (int(out.size()) >= max || s.distance > limit) break;
    std::string ref = glass_reference(*s.glass);
    if (std::find(out.begin(), out.end(), ref) == out.end()) out.push_back(std::move(ref));
  }
  return out;
}

std::string unknown_glass_message(std::string_view name) {
  std::string_view rest;
  if (split_maker(name, rest) == -2) {
    std::string msg = "unknown glass maker " + quote(name.substr(0, name.find(':'))) + " in " + quote(name) +
                      " (the catalogs are";
    for (const std::string& m : glass_makers()) msg += " " + m;
    return msg + ")";
  }
  std::string msg = "unknown glass " + quote(name);
  auto near = suggest_glasses(name);
  if (!near.empty()) {
    msg += " (did you mean";
    for (size_t k = 0; k < near.size(); ++k) msg += (k ? ", " : " ") + near[k];
    msg += "?)";
  }
  return msg;
}

int glass_code(double nd, double vd) {
  if (!(nd >= 1 && nd < 10) || !(vd > 0 && vd < 100)) return 0;
  return int(std::lround(1000 * (nd - 1))) * 1000 + int(std::lround(10 * vd));
}

std::optional<Glass> match_glass_code(double nd, double vd, std::string_view old_name) {
  const int code = glass_code(nd, vd);
  if (code == 0) return std::nullopt;
  const std::string key = normalize_glass_name(old_name.substr(0, 64));
  const Glass* best = nullptr;
  int best_code = 0, best_name = 0;
  double best_gap = 0;
  for (const Glass& g : catalogs().glasses) {
    // The glass's own nd/Vd, not its maker's code label (a variant may carry its base glass's).
    const int own = glass_code(g.dispersion.nd, g.dispersion.vd);
    const int dn = std::abs(own / 1000 - code / 1000), dv = std::abs(own % 1000 - code % 1000);
    if (dn > 1 || dv > 5) continue;
    const int by_code = 10 * dn + dv;
    const int by_name = name_distance(key, normalize_glass_name(g.name));
    const double gap = std::hypot((g.dispersion.nd - nd) / 1e-3, (g.dispersion.vd - vd) / 1e-1);
    if (!best || std::tie(by_code, by_name, gap) < std::tie(best_code, best_name, best_gap)) {
      best = &g;
      best_code = by_code;
      best_name = by_name;
      best_gap = gap;
    }
  }
  if (!best) return std::nullopt;
  return *best;
}

} // namespace polyc::frontend
