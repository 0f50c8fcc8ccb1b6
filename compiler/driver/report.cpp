// Path listing and term statistics.
#include "compiler/driver/report.h"

#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

namespace polyc::driver {
using paths::LightPath;
namespace {

void header(std::ostringstream& o, const Compilation& m) {
  const LensSystem& lens = m.lens();
  const int n = int(lens.surfaces.size()), r = paths::reflecting_surface_count(lens);
  o << "lens: " << (lens.name.empty() ? "(unnamed)" : lens.name) << ", " << n << " surfaces, " << r << " can reflect";
  if (lens.stop_index >= 0) o << ", stop: surface " << lens.stop_index + 1;
  o << "\n";
  int image = 0, ghosts = 0;
  for (const LightPath& p : m.paths) (p.ghost ? ghosts : image)++;
  o << "paths: " << m.paths.size() << "\n";
  o << "image: " << image << "\n";
  o << "ghosts: " << ghosts;
  if (m.setup.scene.ghosts) {
    o << " (" << paths::ghost_count(lens) << " = " << r << "*" << r - 1 << "/2 pairs of reflecting surfaces";
    if (lens.stop_index >= 0 && !paths::can_reflect(lens, lens.stop_index))
      o << "; the stop cannot reflect, counting it as the paper does gives " << n * (n - 1) / 2;
    o << ")";
  }
  o << "\n";
  // Surfaces with one medium on both sides reflect nothing: no ghost is generated at them.
  if (r < n) {
    o << "not reflecting: " << n - r << " (same medium on both sides):";
    for (int i = 0; i < n; ++i)
      if (!paths::can_reflect(lens, i)) o << " " << i + 1 << " (" << paths::why_not_reflecting(lens, i) << ")";
    o << "\n";
  }
  o << "culled: " << m.culled.size();
  if (!m.culled.empty()) o << " (ghost energy below " << m.setup.scene.ghost_threshold << ")";
  o << "\n";
  o << "degree: " << m.setup.degree << "\n";
  o << "inputs:";
  for (const auto& v : m.setup.inputs) o << " " << v.name;
  o << "\n";
}

} // namespace

std::vector<int> terms_per_degree(const poly::Output& output, int degree, double rel_tolerance) {
  std::vector<int> c(size_t(std::max(degree, 0)) + 1, 0);
  double largest = 0;
  for (const poly::Term& t : output.terms) largest = std::max(largest, std::abs(t.coefficient));
  for (const poly::Term& t : output.terms) {
    if (!(std::abs(t.coefficient) > rel_tolerance * largest)) continue;
    int d = 0;
    for (auto e : t.exponents) d += e;
    if (d < int(c.size())) c[size_t(d)]++;
  }
  return c;
}

std::string format_setup(const Compilation& c) { return paths::to_text(c.setup); }

std::string format_paths(const Compilation& m) {
  std::ostringstream o;
  header(o, m);
  o << "entrance: " << m.setup.plane.parameterization << " plane at z = " << m.setup.plane.z
    << " mm from the first vertex\n";
  for (const passes::GhostEnergy& g : m.culled) o << "culled " << g.name << " (energy " << g.energy << ")\n";
  for (const LightPath& p : m.paths) o << "\n" << paths::describe(p, m.lens());
  return o.str();
}

std::string format_stats(const Compilation& m, bool per_path, double rel_tolerance) {
  std::ostringstream o;
  header(o, m);
  const int N = m.setup.degree;
  auto row = [&](const std::string& name, const std::vector<long>& c) {
    long total = 0;
    o << "  " << std::left << std::setw(10) << name << std::right;
    for (long v : c) {
      o << " " << std::setw(6) << v;
      total += v;
    }
    o << " " << std::setw(8) << total << "\n";
  };
  o << "terms per total degree:    ";
  for (int d = 0; d <= N; ++d) o << " " << std::setw(6) << ("d" + std::to_string(d));
  o << " " << std::setw(8) << "all"
    << "\n";
  std::vector<std::string> order;
  std::map<std::string, std::vector<long>> totals;
  std::vector<long> all(size_t(N) + 1, 0);
  for (const poly::PolySystem& s : m.systems) {
    if (per_path) o << s.name << "\n";
    for (const poly::Output& out : s.outputs) {
      const std::vector<int> c = terms_per_degree(out, N, rel_tolerance);
      std::vector<long> cl(c.begin(), c.end());
      if (per_path) row(out.name, cl);
      auto [it, fresh] = totals.try_emplace(out.name, std::vector<long>(size_t(N) + 1, 0));
      if (fresh) order.push_back(out.name);
      for (size_t d = 0; d < cl.size(); ++d) {
        it->second[d] += cl[d];
        all[d] += cl[d];
      }
    }
  }
  o << "totals over " << m.systems.size() << " paths\n";
  for (const std::string& name : order) row(name, totals[name]);
  row("all", all);
  return o.str();
}

} // namespace polyc::driver
