// Text, CSV and JSON forms of series and polynomial systems.
#include "compiler/poly/print.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <istream>
#include <map>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace polyc::poly {
namespace {

std::string format_coefficient(double c, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%+.*e", digits, c);
  return buffer;
}

std::string monomial_text(const Exponents& e, const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t v = 0; v < names.size(); ++v)
    if (e[v]) {
      s.append(" ").append(names[v]).append("^").append(std::to_string(e[v]));
    }
  return s;
}

// Accuracy figures are in mm; the text form shows µm with 4 significant digits.
std::string format_error_um(double mm) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.4g", mm * 1e3);
  return buffer;
}

// Carried in CSV only when there is something to say: a measurement or a non-Taylor method.
bool has_accuracy(const PolySystem& s) { return s.accuracy.measured() || s.accuracy.method != "taylor"; }

constexpr const char* kAccuracyTag = "# accuracy,";
constexpr const char* kInputTag = "# input,";

// A number field of a comment line; `fail` on anything else.
template <class Fail> double read_number(const std::string& x, const std::string& what, Fail fail) {
  char* end = nullptr;
  const double v = std::strtod(x.c_str(), &end);
  if (x.empty() || end != x.c_str() + x.size() || std::isnan(v)) fail(what + " `" + x + "` is not a number");
  return v;
}

// `# input,<path>,<name>,<offset>,<scale>`: the normalization u = (p - offset) / scale.
struct InputScaling {
  std::string path, name;
  double offset = 0, scale = 1;
};
template <class Fail> InputScaling read_input_scaling(const std::vector<std::string>& f, Fail fail) {
  if (f.size() != 5) fail("expected `# input,path,name,offset,scale`");
  InputScaling s{f[1], f[2], read_number(f[3], "offset", fail), read_number(f[4], "scale", fail)};
  if (!std::isfinite(s.offset) || !std::isfinite(s.scale) || s.scale == 0.0)
    fail("input `" + s.name + "` of `" + s.path + "` needs a finite offset and a finite, nonzero scale");
  return s;
}

std::string json_escape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out;
}

// `# accuracy,<path>,<method>,<max_error_mm>,<rms_error_mm>,<rays>` split at the commas.
template <class Fail> std::pair<std::string, Accuracy> read_accuracy(const std::vector<std::string>& f, Fail fail) {
  if (f.size() != 6) fail("expected `# accuracy,path,method,max_error_mm,rms_error_mm,rays`");
  Accuracy a;
  a.method = f[2];
  if (a.method.empty()) fail("accuracy of `" + f[1] + "` names no method");
  a.max_error = read_number(f[3], "max_error_mm", fail);
  a.rms_error = read_number(f[4], "rms_error_mm", fail);
  auto [p, ec] = std::from_chars(f[5].data(), f[5].data() + f[5].size(), a.rays);
  if (ec != std::errc() || p != f[5].data() + f[5].size() || f[5].empty()) fail("rays `" + f[5] + "` is not a count");
  return {f[1], std::move(a)};
}

// JSON has no infinity (a polynomial that overflows on some ray): null, as for "not measured".
std::string json_number(bool present, double v) {
  return present && std::isfinite(v) ? format_coefficient(v, 16) : "null";
}

} // namespace

std::vector<std::string> variable_names(int variables, const std::vector<std::string>& names) {
  std::vector<std::string> out(names.begin(), names.begin() + std::min<std::size_t>(names.size(), variables));
  for (int v = static_cast<int>(out.size()); v < variables; ++v) out.push_back("u" + std::to_string(v));
  return out;
}

std::string to_text(const Tps& series, const std::vector<std::string>& names) {
  if (!series.has_table())
    return series.constant_term() == 0.0 ? "0\n" : format_coefficient(series.constant_term(), 15) + "\n";
  const auto n = variable_names(series.variables(), names);
  const MonomialTable& t = *series.table();
  std::string s;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double c = series.coefficients()[i];
    if (c == 0.0) continue;
    s += format_coefficient(c, 15) + monomial_text(t.exponents(i), n) + "\n";
  }
  return s.empty() ? "0\n" : s;
}

PolySystem to_poly_system(const TpsSystem& system, std::string name, std::vector<Variable> inputs,
                          const std::vector<std::string>& output_names) {
  PolySystem p;
  p.name = std::move(name);
  p.degree = system.degree();
  const int V = system.variables();
  if (inputs.size() != static_cast<std::size_t>(V))
    throw TpsError("to_poly_system: " + std::to_string(inputs.size()) + " inputs for a system in " + std::to_string(V) +
                   " variables");
  p.inputs = std::move(inputs);
  const auto names = variable_names(static_cast<int>(system.size()), output_names);
  for (std::size_t k = 0; k < system.size(); ++k) {
    Output out;
    out.name = names[k];
    const Tps& s = system[k];
    if (!s.has_table()) {
      if (s.constant_term() != 0.0) out.terms.push_back({Exponents{}, s.constant_term()});
    } else {
      const MonomialTable& t = *s.table();
      for (std::size_t i = 0; i < t.size(); ++i)
        if (s.coefficients()[i] != 0.0) out.terms.push_back({t.exponents(i), s.coefficients()[i]});
    }
    p.outputs.push_back(std::move(out));
  }
  return p;
}

std::string to_text(const Accuracy& a) {
  if (!a.measured()) return a.method + ", not measured";
  return a.method + ": max " + format_error_um(a.max_error) + " um, rms " + format_error_um(a.rms_error) + " um over " +
         std::to_string(a.rays) + " test rays";
}

std::string to_text(const PolySystem& system) {
  std::ostringstream out;
  out << "system " << system.name << " degree " << system.degree;
  if (has_accuracy(system)) out << ", " << to_text(system.accuracy);
  out << "\n";
  std::vector<std::string> names;
  for (const Variable& v : system.inputs) {
    names.push_back(v.name);
    out << "  input " << v.name << " = (" << v.name << "_physical - " << format_coefficient(v.offset, 6) << ") / "
        << format_coefficient(v.scale, 6) << "\n";
  }
  for (const Output& o : system.outputs) {
    out << "  output " << o.name << " (" << o.terms.size() << " terms)\n";
    for (const Term& t : o.terms)
      out << "    " << format_coefficient(t.coefficient, 15) << monomial_text(t.exponents, names) << "\n";
  }
  return out.str();
}

void write_csv(std::ostream& out, const std::vector<PolySystem>& systems, bool header) {
  if (systems.empty()) return;
  if (header) {
    out << "path,output";
    for (const Variable& v : systems.front().inputs) out << "," << v.name;
    out << ",coefficient\n";
  }
  for (const PolySystem& s : systems)
    for (const Output& o : s.outputs)
      for (const Term& t : o.terms) {
        out << s.name << "," << o.name;
        for (std::size_t v = 0; v < s.inputs.size(); ++v) out << "," << int(t.exponents[v]);
        out << "," << format_coefficient(t.coefficient, 16) << "\n";
      }
  // Comment lines after the terms, so readers that skip '#' lines (and the term rows' layout)
  // are unchanged; read_csv reads them back. Identity scalings are left out.
  bool scaled = false;
  for (const PolySystem& s : systems)
    for (const Variable& v : s.inputs) {
      if (v.offset == 0.0 && v.scale == 1.0) continue;
      if (!scaled && header) out << "# input: path,name,offset,scale (the polynomial is in (p - offset) / scale)\n";
      scaled = true;
      out << kInputTag << s.name << "," << v.name << "," << format_coefficient(v.offset, 16) << ","
          << format_coefficient(v.scale, 16) << "\n";
    }
  bool described = false;
  for (const PolySystem& s : systems) {
    if (!has_accuracy(s)) continue;
    if (!described && header) out << "# accuracy: path,method,max_error_mm,rms_error_mm,rays\n";
    described = true;
    out << kAccuracyTag << s.name << "," << s.accuracy.method << "," << format_coefficient(s.accuracy.max_error, 16)
        << "," << format_coefficient(s.accuracy.rms_error, 16) << "," << s.accuracy.rays << "\n";
  }
}

void write_json(std::ostream& out, const std::vector<PolySystem>& systems) {
  out << "[\n";
  for (std::size_t si = 0; si < systems.size(); ++si) {
    const PolySystem& s = systems[si];
    out << "  {\"path\": \"" << json_escape(s.name) << "\", \"degree\": " << s.degree << ", \"inputs\": [";
    for (std::size_t v = 0; v < s.inputs.size(); ++v)
      out << (v ? ", " : "") << "{\"name\": \"" << json_escape(s.inputs[v].name)
          << "\", \"offset\": " << format_coefficient(s.inputs[v].offset, 16)
          << ", \"scale\": " << format_coefficient(s.inputs[v].scale, 16) << "}";
    out << "],\n   \"accuracy\": {\"method\": \"" << json_escape(s.accuracy.method)
        << "\", \"max_error_mm\": " << json_number(s.accuracy.measured(), s.accuracy.max_error)
        << ", \"rms_error_mm\": " << json_number(s.accuracy.measured(), s.accuracy.rms_error)
        << ", \"rays\": " << s.accuracy.rays << "},";
    out << "\n   \"outputs\": [\n";
    for (std::size_t k = 0; k < s.outputs.size(); ++k) {
      const Output& o = s.outputs[k];
      out << "    {\"name\": \"" << json_escape(o.name) << "\", \"terms\": [";
      for (std::size_t i = 0; i < o.terms.size(); ++i) {
        out << (i ? ", " : "") << "[[";
        for (std::size_t v = 0; v < s.inputs.size(); ++v) out << (v ? "," : "") << int(o.terms[i].exponents[v]);
        out << "], " << format_coefficient(o.terms[i].coefficient, 16) << "]";
      }
      out << "]}" << (k + 1 < s.outputs.size() ? "," : "") << "\n";
    }
    out << "   ]}" << (si + 1 < systems.size() ? "," : "") << "\n";
  }
  out << "]\n";
}

std::vector<PolySystem> read_csv(std::istream& in, const std::string& filename) {
  auto fail = [&](int line, const std::string& what) {
    throw std::runtime_error(filename + ":" + std::to_string(line) + ": error: " + what);
  };
  auto split = [](const std::string& line) {
    std::vector<std::string> fields;
    std::string field;
    std::istringstream s(line);
    while (std::getline(s, field, ',')) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    return fields;
  };
  std::string line;
  int lineno = 1;
  if (!std::getline(in, line)) fail(1, "empty file; expected a header `path,output,<inputs...>,coefficient`");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  auto header = split(line);
  if (header.size() < 4 || header[0] != "path" || header[1] != "output" || header.back() != "coefficient")
    fail(1, "expected a header `path,output,<inputs...>,coefficient`");
  const std::size_t V = header.size() - 3;
  if (V > static_cast<std::size_t>(kMaxVariables)) fail(1, "more than " + std::to_string(kMaxVariables) + " inputs");
  std::vector<PolySystem> systems;
  std::map<std::string, std::size_t> by_name;
  std::vector<std::pair<int, std::pair<std::string, Accuracy>>> accuracies; // line, path, figures
  std::vector<std::pair<int, InputScaling>> scalings;                       // line, scaling
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line.rfind(kAccuracyTag, 0) == 0) {
      accuracies.emplace_back(lineno, read_accuracy(split(line), [&](const std::string& w) { fail(lineno, w); }));
      continue;
    }
    if (line.rfind(kInputTag, 0) == 0) {
      scalings.emplace_back(lineno, read_input_scaling(split(line), [&](const std::string& w) { fail(lineno, w); }));
      continue;
    }
    if (line.front() == '#') continue; // a comment
    auto f = split(line);
    if (f.size() != header.size())
      fail(lineno, "expected " + std::to_string(header.size()) + " fields, found " + std::to_string(f.size()));
    auto [it, fresh] = by_name.try_emplace(f[0], systems.size());
    if (fresh) {
      PolySystem s;
      s.name = f[0];
      for (std::size_t v = 0; v < V; ++v) s.inputs.push_back({header[2 + v], 0.0, 1.0});
      systems.push_back(std::move(s));
    }
    PolySystem& s = systems[it->second];
    Output* out = nullptr;
    for (Output& o : s.outputs)
      if (o.name == f[1]) out = &o;
    if (!out) {
      s.outputs.push_back({f[1], {}});
      out = &s.outputs.back();
    }
    Term term;
    int degree = 0;
    for (std::size_t v = 0; v < V; ++v) {
      int e = -1;
      const std::string& x = f[2 + v];
      auto [p, ec] = std::from_chars(x.data(), x.data() + x.size(), e);
      if (ec != std::errc() || p != x.data() + x.size() || e < 0 || e > kMaxDegree)
        fail(lineno,
             "exponent `" + x + "` of " + header[2 + v] + " is not an integer in 0.." + std::to_string(kMaxDegree));
      term.exponents[v] = static_cast<std::uint8_t>(e);
      degree += e;
    }
    if (degree > kMaxDegree)
      fail(lineno, "total degree " + std::to_string(degree) + " exceeds " + std::to_string(kMaxDegree));
    const std::string& c = f.back();
    char* end = nullptr;
    term.coefficient = std::strtod(c.c_str(), &end);
    if (c.empty() || end != c.c_str() + c.size() || !std::isfinite(term.coefficient))
      fail(lineno, "coefficient `" + c + "` is not a finite number");
    s.degree = std::max(s.degree, degree);
    out->terms.push_back(term);
  }
  if (systems.empty())
    fail(lineno, "no term rows: expected rows `path,output,<exponents...>,coefficient` after the header");
  for (const auto& [at, s] : scalings) {
    auto it = by_name.find(s.path);
    if (it == by_name.end()) fail(at, "input scaling of path `" + s.path + "`, which has no terms in this file");
    bool found = false;
    for (Variable& v : systems[it->second].inputs)
      if (v.name == s.name) v.offset = s.offset, v.scale = s.scale, found = true;
    if (!found) fail(at, "path `" + s.path + "` has no input `" + s.name + "` (the header names the inputs)");
  }
  for (auto& [at, named] : accuracies) {
    auto it = by_name.find(named.first);
    if (it == by_name.end()) fail(at, "accuracy of path `" + named.first + "`, which has no terms in this file");
    systems[it->second].accuracy = std::move(named.second);
  }
  return systems;
}

} // namespace polyc::poly
