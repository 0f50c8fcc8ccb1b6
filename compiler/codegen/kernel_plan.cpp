// Grouping paths into kernels by sparsity pattern, and laying out their coefficient tables.
#include "compiler/codegen/kernel_plan.h"

#include "compiler/codegen/codegen.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace polyc::codegen {

int total_degree(const poly::Exponents& e, int num_inputs) {
  int d = 0;
  for (int v = 0; v < num_inputs; ++v) d += e[v];
  return d;
}

bool graded_less(const poly::Exponents& a, const poly::Exponents& b, int num_inputs) {
  int da = total_degree(a, num_inputs), db = total_degree(b, num_inputs);
  if (da != db) return da < db;
  for (int v = 0; v < num_inputs; ++v)
    if (a[v] != b[v]) return a[v] > b[v]; // x^2 before x*y: first variable most significant
  return false;
}

std::size_t Pattern::num_terms() const {
  std::size_t n = 0;
  for (const auto& o : outputs) n += o.size();
  return n;
}

namespace {

std::string path_label(const poly::PolySystem& s, std::size_t index) {
  return s.name.empty() ? "path #" + std::to_string(index) : "path '" + s.name + "'";
}

void validate(const poly::PolySystem& s, std::size_t index) {
  const std::string where = path_label(s, index);
  const int n = static_cast<int>(s.inputs.size());
  if (n < 1 || n > poly::kMaxVariables)
    throw CodegenError(where + ": has " + std::to_string(n) + " inputs; polyc compiles 1 to " +
                       std::to_string(poly::kMaxVariables));
  if (s.outputs.empty()) throw CodegenError(where + ": has no outputs");
  for (const poly::Variable& v : s.inputs) {
    if (v.name.empty()) throw CodegenError(where + ": an input has no name");
    if (!std::isfinite(v.offset) || !std::isfinite(v.scale) || v.scale == 0.0)
      throw CodegenError(where + ": input '" + v.name + "' has offset " + std::to_string(v.offset) + " and scale " +
                         std::to_string(v.scale) + "; the scale must be finite and nonzero");
  }
  for (const poly::Output& o : s.outputs) {
    if (o.name.empty()) throw CodegenError(where + ": an output has no name");
    for (const poly::Term& t : o.terms) {
      if (!std::isfinite(t.coefficient))
        throw CodegenError(where + ", output '" + o.name + "': coefficient " + std::to_string(t.coefficient) +
                           " is not finite");
      for (int v = n; v < poly::kMaxVariables; ++v)
        if (t.exponents[v] != 0)
          throw CodegenError(where + ", output '" + o.name +
                             "': a term has a nonzero exponent of "
                             "variable " +
                             std::to_string(v) + " but the system has only " + std::to_string(n) + " inputs");
      if (total_degree(t.exponents, n) > poly::kMaxDegree)
        throw CodegenError(where + ", output '" + o.name + "': a term exceeds degree " +
                           std::to_string(poly::kMaxDegree));
    }
  }
}

// Per output: monomial → summed coefficient, zeros dropped.
using Coefficients = std::vector<std::map<poly::Exponents, double>>;

Coefficients coefficients_of(const poly::PolySystem& s) {
  Coefficients c(s.outputs.size());
  for (std::size_t o = 0; o < s.outputs.size(); ++o) {
    for (const poly::Term& t : s.outputs[o].terms) c[o][t.exponents] += t.coefficient;
    std::erase_if(c[o], [](const auto& kv) { return kv.second == 0.0; });
  }
  return c;
}

Pattern pattern_from(const Coefficients& c, int num_inputs) {
  Pattern p;
  p.num_inputs = num_inputs;
  p.outputs.resize(c.size());
  for (std::size_t o = 0; o < c.size(); ++o) {
    for (const auto& [e, value] : c[o]) {
      p.outputs[o].push_back(e);
      p.degree = std::max(p.degree, total_degree(e, num_inputs));
    }
    std::sort(p.outputs[o].begin(), p.outputs[o].end(),
              [num_inputs](const auto& a, const auto& b) { return graded_less(a, b, num_inputs); });
  }
  return p;
}

bool same_shape(const Pattern& a, const Pattern& b) {
  return a.num_inputs == b.num_inputs && a.outputs.size() == b.outputs.size();
}

} // namespace

Pattern pattern_of(const poly::PolySystem& system) {
  return pattern_from(coefficients_of(system), static_cast<int>(system.inputs.size()));
}

Pattern pattern_union(const Pattern& a, const Pattern& b) {
  Pattern u;
  u.num_inputs = a.num_inputs;
  u.degree = std::max(a.degree, b.degree);
  u.outputs.resize(a.outputs.size());
  const int n = a.num_inputs;
  auto less = [n](const auto& x, const auto& y) { return graded_less(x, y, n); };
  for (std::size_t o = 0; o < a.outputs.size(); ++o)
    std::set_union(a.outputs[o].begin(), a.outputs[o].end(), b.outputs[o].begin(), b.outputs[o].end(),
                   std::back_inserter(u.outputs[o]), less);
  return u;
}

std::size_t union_terms(const Pattern& a, const Pattern& b) { return pattern_union(a, b).num_terms(); }

unsigned auto_accumulators(int num_outputs) {
  return static_cast<unsigned>(std::clamp((8 + num_outputs - 1) / num_outputs, 1, 4));
}

unsigned flops_per_ray(const KernelSpec& k) {
  const std::size_t normalization = 2 * static_cast<std::size_t>(k.pattern.num_inputs);
  if (k.walk == Walk::horner) // a multiply-add per node, plain multiplies counted once
    return static_cast<unsigned>(normalization + 2 * k.horner.operations() - k.horner.multiplies());
  const unsigned acc = k.accumulators;
  std::size_t flops = normalization + k.tree.multiplies();
  for (const MonomialNode& node : k.tree.nodes())
    if (node.degree > 0) flops += 2 * node.uses.size();
  if (acc > 1) flops += (acc - 1) * k.pattern.outputs.size();
  return static_cast<unsigned>(flops);
}

namespace {

std::string count(std::size_t n, const char* noun) { return std::to_string(n) + " " + noun + (n == 1 ? "" : "s"); }

// kernel k0 shared: 5 inputs, 9 outputs, degree 3, 144 terms [16 16 ...], 48 monomials,
// 42 multiplies, 320 FLOPs/ray, 1 accumulator, 861 paths[, multi-path entry]
// (accumulators and the multi-path entry are set by the code generator after planning).
std::string kernel_line(const KernelSpec& k) {
  const Pattern& p = k.pattern;
  std::string line = "kernel " + k.name + (k.folded ? " folded" : " shared") + ": " + std::to_string(p.num_inputs) +
                     " inputs, " + std::to_string(p.outputs.size()) + " outputs, degree " + std::to_string(p.degree) +
                     ", " + std::to_string(p.num_terms()) + " terms [";
  for (std::size_t o = 0; o < p.outputs.size(); ++o) line += (o ? " " : "") + std::to_string(p.outputs[o].size());
  if (k.walk == Walk::horner)
    line += "], Horner: " + std::to_string(k.horner.operations()) + " operations (" +
            std::to_string(k.horner.multiplies()) + " multiplies), ";
  else
    line += "], " + std::to_string(k.tree.monomials()) + " monomials, " + std::to_string(k.tree.multiplies()) +
            " multiplies, ";
  line += std::to_string(flops_per_ray(k)) + " FLOPs/ray, " + count(k.accumulators, "accumulator") + ", " +
          count(k.paths.size(), "path");
  if (k.multi_path) line += ", multi-path entry";
  return line;
}

} // namespace

std::string to_text(const ModulePlan& plan) {
  std::string text = "; module plan: " + count(plan.kernels.size(), "kernel") + ", " +
                     count(plan.paths.size(), "path") + "\n";
  for (const KernelSpec& k : plan.kernels) text += kernel_line(k) + "\n";
  for (std::size_t i = 0; i < plan.paths.size(); ++i) {
    const PathPlan& p = plan.paths[i];
    text += "path " + std::to_string(i) + " '" + p.name + "' -> ";
    if (p.kernel < 0 || static_cast<std::size_t>(p.kernel) >= plan.kernels.size()) {
      text += "no kernel (index " + std::to_string(p.kernel) + ")\n"; // a plan not made by plan_module
      continue;
    }
    const KernelSpec& k = plan.kernels[static_cast<std::size_t>(p.kernel)];
    text += k.name + ": " + std::to_string(p.nonzero_terms) + " of " + std::to_string(k.pattern.num_terms()) +
            " terms\n";
  }
  return text;
}

ModulePlan plan_module(std::span<const poly::PolySystem> systems, bool fold_constants, double union_slack) {
  if (systems.empty()) throw CodegenError("nothing to compile: no polynomial systems were given");
  std::set<std::string> names;
  for (std::size_t i = 0; i < systems.size(); ++i) {
    validate(systems[i], i);
    if (!systems[i].name.empty() && !names.insert(systems[i].name).second)
      throw CodegenError("two paths are called '" + systems[i].name + "'; path names must be unique within a module");
  }

  std::vector<Coefficients> coeffs;
  std::vector<Pattern> patterns;
  for (const poly::PolySystem& s : systems) {
    coeffs.push_back(coefficients_of(s));
    patterns.push_back(pattern_from(coeffs.back(), static_cast<int>(s.inputs.size())));
  }

  struct Group {
    Pattern pattern;
    std::vector<int> paths;
    std::size_t smallest_member; // terms of the smallest exact pattern merged in
  };
  std::vector<Group> groups;
  if (fold_constants) {
    for (std::size_t i = 0; i < systems.size(); ++i)
      groups.push_back({patterns[i], {static_cast<int>(i)}, patterns[i].num_terms()});
  } else {
    // Exact patterns first.
    for (std::size_t i = 0; i < systems.size(); ++i) {
      auto it = std::find_if(groups.begin(), groups.end(), [&](const Group& g) { return g.pattern == patterns[i]; });
      if (it != groups.end()) it->paths.push_back(static_cast<int>(i));
      else groups.push_back({patterns[i], {static_cast<int>(i)}, patterns[i].num_terms()});
    }
    // Then unions of nearly equal patterns, most-used first so small groups join large ones.
    std::stable_sort(groups.begin(), groups.end(),
                     [](const Group& a, const Group& b) { return a.paths.size() > b.paths.size(); });
    std::vector<Group> merged;
    for (Group& g : groups) {
      Group* best = nullptr;
      std::size_t best_terms = 0;
      for (Group& m : merged) {
        if (!same_shape(m.pattern, g.pattern)) continue;
        std::size_t u = union_terms(m.pattern, g.pattern);
        double limit = (1.0 + union_slack) * static_cast<double>(std::min(m.smallest_member, g.smallest_member));
        if (static_cast<double>(u) <= limit && (!best || u < best_terms)) best = &m, best_terms = u;
      }
      if (best) {
        best->pattern = pattern_union(best->pattern, g.pattern);
        best->paths.insert(best->paths.end(), g.paths.begin(), g.paths.end());
        best->smallest_member = std::min(best->smallest_member, g.smallest_member);
      } else {
        merged.push_back(std::move(g));
      }
    }
    groups = std::move(merged);
    // Kernel order follows the first path that uses each kernel, for stable output.
    for (Group& g : groups) std::sort(g.paths.begin(), g.paths.end());
    std::sort(groups.begin(), groups.end(),
              [](const Group& a, const Group& b) { return a.paths.front() < b.paths.front(); });
  }

  ModulePlan plan;
  plan.paths.resize(systems.size());
  for (std::size_t k = 0; k < groups.size(); ++k) {
    KernelSpec spec;
    spec.name = "k" + std::to_string(k);
    spec.pattern = std::move(groups[k].pattern);
    spec.tree = MonomialTree(spec.pattern);
    spec.paths = groups[k].paths;
    spec.folded = fold_constants;
    for (int p : spec.paths) {
      const poly::PolySystem& s = systems[p];
      PathPlan& pp = plan.paths[p];
      pp.name = s.name;
      pp.kernel = static_cast<int>(k);
      for (const poly::Variable& v : s.inputs) {
        pp.table.push_back(1.0 / v.scale);
        pp.table.push_back(-v.offset / v.scale);
      }
      for (std::size_t o = 0; o < spec.pattern.outputs.size(); ++o)
        for (const poly::Exponents& e : spec.pattern.outputs[o]) {
          auto it = coeffs[p][o].find(e);
          pp.table.push_back(it == coeffs[p][o].end() ? 0.0 : it->second);
        }
      for (const auto& c : coeffs[p]) pp.nonzero_terms += static_cast<int>(c.size());
    }
    plan.kernels.push_back(std::move(spec));
  }
  return plan;
}

} // namespace polyc::codegen
