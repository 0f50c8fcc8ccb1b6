// The embedded Schott catalog: parsed once from the CSV text generated at build time.
#include "frontend/glass_catalog.h"

#include "frontend/text_util.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace polyc::frontend {

extern const char* const kGlassCatalogCsv; // glass_catalog_data.cpp (generated)

namespace {

std::vector<Glass> parse_catalog(std::string_view csv) {
  std::vector<Glass> glasses;
  bool header = true;
  for (const TextLine& line : split_lines(csv)) {
    if (line.text.empty() || line.text.front() == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::vector<std::string_view> f;
    size_t pos = 0;
    while (true) {
      size_t comma = line.text.find(',', pos);
      f.push_back(line.text.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos));
      if (comma == std::string_view::npos) break;
      pos = comma + 1;
    }
    if (f.size() != 11) throw std::logic_error("glass catalog: bad row " + std::to_string(line.number));
    double v[10];
    for (int i = 0; i < 10; ++i) {
      auto x = parse_number(f[size_t(i) + 1]);
      if (!x) throw std::logic_error("glass catalog: bad number in row " + std::to_string(line.number));
      v[i] = *x;
    }
    Glass g;
    g.name = std::string(f[0]);
    g.dispersion.model = Dispersion::Model::Sellmeier;
    g.dispersion.B = {v[0], v[1], v[2]};
    g.dispersion.C = {v[3], v[4], v[5]};
    g.dispersion.nd = v[6];
    g.dispersion.vd = v[7];
    g.dispersion.lambda_min_nm = v[8];
    g.dispersion.lambda_max_nm = v[9];
    glasses.push_back(std::move(g));
  }
  return glasses;
}

const std::vector<Glass>& catalog() {
  static const std::vector<Glass> glasses = parse_catalog(kGlassCatalogCsv);
  return glasses;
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

} // namespace

std::string normalize_glass_name(std::string_view name) {
  std::string out;
  for (char c : name)
    if (std::isalnum(static_cast<unsigned char>(c))) out += char(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::span<const Glass> glass_catalog() { return catalog(); }

std::optional<Glass> find_glass(std::string_view name) {
  const std::string key = normalize_glass_name(name);
  if (key.empty()) return std::nullopt;
  for (const Glass& g : catalog())
    if (normalize_glass_name(g.name) == key) return g;
  return std::nullopt;
}

std::vector<std::string> suggest_glasses(std::string_view name, int max) {
  const std::string key = normalize_glass_name(name.substr(0, 64));
  struct Scored {
    int distance, common;
    std::string name;
  };
  std::vector<Scored> scored;
  for (const Glass& g : catalog()) {
    const std::string n = normalize_glass_name(g.name);
    int d = edit_distance(key, n);
    // A legacy name is often the modern one without its "N-" (LAK9 → N-LAK9): rank those first.
    if (n.size() > key.size() && n.ends_with(key) && n.size() - key.size() <= 2) d = 0;
    // Ties go to the name sharing the most characters (NSF75: N-SF57 before N-SF15).
    int common = 0;
    std::string rest = n;
    for (char c : key)
      if (auto p = rest.find(c); p != std::string::npos) {
        ++common;
        rest.erase(p, 1);
      }
    scored.push_back({d, common, g.name});
  }
  std::stable_sort(scored.begin(), scored.end(), [](const Scored& a, const Scored& b) {
    return a.distance != b.distance ? a.distance < b.distance : a.common > b.common;
  });
  std::vector<std::string> out;
  const int limit = std::max<int>(2, int(key.size()) / 2); // beyond that it is a guess
  for (auto& [d, c, n] : scored) {
    if (int(out.size()) >= max || d > limit) break;
    out.push_back(n);
  }
  return out;
}

} // namespace polyc::frontend
