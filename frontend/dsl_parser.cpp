// The .lens parser: tokens → LensFile, then validate(). Recursive descent over a small
// keyword-led grammar (docs/lens-language.md). On an error it reports, skips to the next
// statement keyword and goes on, so one run shows several mistakes.
#include "frontend/coatings.h"
#include "frontend/dsl_lexer.h"
#include "frontend/glass_catalog.h"
#include "frontend/load.h"
#include "frontend/media.h"
#include "frontend/text_util.h"
#include "frontend/validate.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <optional>

namespace polyc::frontend {
namespace {

using Kind = Token::Kind;

const std::vector<std::string_view> kLensItems = {"source", "units", "sensor", "focus", "zoom", "surface", "stop"};
const std::vector<std::string_view> kSurfaceItems = {
    "radius", "flat",      "cylinder", "conic",         "a4",      "a6",  "a8",
    "a10",    "thickness", "medium",   "semi_aperture", "coating", "iris"};
const std::vector<std::string_view> kSceneItems = {
    "degree", "wavelength", "band", "vary", "zoom", "paths", "outputs", "tolerance", "ghost_threshold", "inputs"};

int edit_distance(std::string_view a, std::string_view b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = int(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = int(i);
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// "did you mean 'x'?" for a misspelt keyword, and the list of what is allowed.
std::string expected_one_of(std::string_view got, const std::vector<std::string_view>& words) {
  std::string best;
  int best_d = 3;
  for (auto w : words) {
    int d = edit_distance(lower(got.substr(0, 64)), w);
    if (d < best_d) {
      best_d = d;
      best = w;
    }
  }
  std::string out;
  if (!best.empty()) out = " (did you mean '" + best + "'?)";
  out += "; expected one of:";
  for (auto w : words) out += " " + std::string(w);
  return out;
}

struct LengthUnit {
  std::string_view name;
  double mm;
};
constexpr LengthUnit kLengthUnits[] = {{"mm", 1.0}, {"cm", 10.0}, {"m", 1000.0}, {"in", 25.4}, {"um", 1e-3}};

class Parser {
public:
  Parser(std::vector<Token> tokens, DiagnosticEngine& diag, const std::string& file)
      : toks_(std::move(tokens)), diag_(diag), file_(file) {}

  LensFile parse(SourceMap& map) {
    LensFile out;
    bool have_lens = false, have_scene = false;
    while (!at(Kind::End) && !too_many_errors()) {
      if (is_word("lens")) {
        if (have_lens) error(cur(), "a file holds one lens; this is a second `lens` block", 4);
        have_lens = true;
        parse_lens(out, map);
      } else if (is_word("scene")) {
        if (have_scene) error(cur(), "a second `scene` block: merge it into the first", 5);
        have_scene = true;
        parse_scene(out, map);
      } else {
        error(cur(), "expected `lens \"NAME\" { ... }` or `scene { ... }`, found " + describe(cur()));
        skip_to_top_level();
      }
    }
    if (!have_lens && !diag_.has_errors())
      error(cur(), "no lens in this file: write `lens \"NAME\" { surface { ... } ... }`");
    resolve_scene_zoom(out, map);
    return out;
  }

private:
  // ---- token helpers ----------------------------------------------------------------------
  const Token& cur() const { return toks_[pos_]; }
  bool at(Kind k) const { return cur().kind == k; }
  bool is_word(std::string_view w) const { return at(Kind::Identifier) && cur().text == w; }
  const Token& advance() {
    const Token& t = toks_[pos_];
    if (pos_ + 1 < toks_.size()) ++pos_;
    return t;
  }
  bool too_many_errors() const { return diag_.error_count() >= DiagnosticEngine::kMaxErrors; }
  SourceLoc loc(const Token& t) const { return {file_, t.line, t.column}; }
  void error(const Token& t, std::string msg, int len = 0) {
    diag_.error(t.line, t.column, std::move(msg), len > 0 ? len : std::max<int>(1, int(t.text.size())));
  }
  static std::string describe(const Token& t) {
    if (t.kind == Kind::Identifier || t.kind == Kind::Number) return quote(t.text);
    if (t.kind == Kind::String) return "the string " + quote(t.value);
    return token_kind_name(t.kind);
  }
  bool expect(Kind k, std::string_view what) {
    if (at(k)) {
      advance();
      return true;
    }
    error(cur(),
          "expected " + std::string(token_kind_name(k)) + " " + std::string(what) + ", found " + describe(cur()));
    return false;
  }
  // Skips a balanced { } group starting at the current '{'.
  void skip_block() {
    int depth = 0;
    do {
      if (at(Kind::LBrace)) ++depth;
      if (at(Kind::RBrace)) --depth;
      if (at(Kind::End)) return;
      advance();
    } while (depth > 0);
  }
  // Error recovery inside a block: to the next keyword of `words` at this depth, or '}'.
  void skip_to(const std::vector<std::string_view>& words) {
    int depth = 0;
    while (!at(Kind::End)) {
      if (at(Kind::LBrace) || at(Kind::LBracket)) ++depth;
      if (at(Kind::RBrace) || at(Kind::RBracket)) {
        if (depth == 0) return;
        --depth;
      }
      if (depth == 0 && at(Kind::Identifier) && std::find(words.begin(), words.end(), cur().text) != words.end())
        return;
      advance();
    }
  }
  void skip_to_top_level() {
    while (!at(Kind::End) && !is_word("lens") && !is_word("scene")) {
      if (at(Kind::LBrace)) skip_block();
      else advance();
    }
  }

  // ---- values -------------------------------------------------------------------------------
  std::optional<double> number(std::string_view what) {
    if (at(Kind::Number)) return advance().number;
    error(cur(), "expected a number for " + std::string(what) + ", found " + describe(cur()));
    return std::nullopt;
  }
  std::optional<long> integer(std::string_view what) {
    if (at(Kind::Number)) {
      const Token& t = advance();
      if (t.number == std::floor(t.number) && std::abs(t.number) < 1e6) return long(t.number);
      error(t, "expected a whole number for " + std::string(what) + ", found " + quote(t.text));
      return std::nullopt;
    }
    error(cur(), "expected a whole number for " + std::string(what) + ", found " + describe(cur()));
    return std::nullopt;
  }
  // A length: NUMBER [unit], in mm.
  std::optional<double> length(std::string_view what) {
    auto v = number(what);
    if (!v) return v;
    if (at(Kind::Identifier))
      for (const auto& u : kLengthUnits)
        if (cur().text == u.name) {
          advance();
          return *v * u.mm;
        }
    return *v * unit_mm_;
  }
  std::optional<double> wavelength(std::string_view what) {
    auto v = number(what);
    if (!v) return v;
    if (is_word("nm")) {
      advance();
      return v;
    }
    if (is_word("um")) {
      advance();
      return *v * 1000;
    }
    return v;
  }
  std::optional<double> angle(std::string_view what) {
    auto v = number(what);
    if (!v) return v;
    if (is_word("deg")) {
      advance();
      return v;
    }
    if (is_word("rad")) {
      advance();
      return *v * 180 / M_PI;
    }
    return v;
  }
  // [a, b, c] of identifiers, each one of `allowed` (or any name when allowed is empty).
  std::optional<std::vector<std::pair<std::string, Token>>> name_list(std::string_view what,
                                                                      const std::vector<std::string_view>& allowed) {
    std::vector<std::pair<std::string, Token>> out;
    if (!expect(Kind::LBracket, "to start the list of " + std::string(what))) return std::nullopt;
    while (!at(Kind::RBracket)) {
      if (!at(Kind::Identifier)) {
        error(cur(), "expected a name in the list of " + std::string(what) + ", found " + describe(cur()));
        return std::nullopt;
      }
      const Token& t = advance();
      if (allowed.size() && std::find(allowed.begin(), allowed.end(), t.text) == allowed.end()) {
        error(t, "unknown " + std::string(what) + " " + quote(t.text) + expected_one_of(t.text, allowed));
      }
      out.push_back({std::string(t.text), t});
      if (out.size() > size_t(kMaxZoomPositions)) {
        error(t, "list too long");
        return std::nullopt;
      }
      if (at(Kind::Comma)) advance();
      else if (!at(Kind::RBracket)) {
        error(cur(), "expected ',' or ']' in the list of " + std::string(what) + ", found " + describe(cur()));
        return std::nullopt;
      }
    }
    advance();
    return out;
  }

  // ---- lens ---------------------------------------------------------------------------------
  void parse_lens(LensFile& out, SourceMap& map) {
    map.lens = loc(cur());
    advance(); // lens
    if (at(Kind::String)) {
      out.lens.name = advance().value;
    } else {
      error(cur(), "expected the lens name as a string after `lens`, e.g. lens \"Brendel Tessar\" { ... }");
      if (at(Kind::Identifier)) advance();
    }
    if (!expect(Kind::LBrace, "to open the lens block")) {
      skip_to_top_level();
      return;
    }
    bool seen_surface = false, seen_source = false, seen_units = false, seen_sensor = false, seen_zoom = false,
         seen_focus = false;
    while (!at(Kind::RBrace) && !at(Kind::End) && !too_many_errors()) {
      const Token& kw = cur();
      if (!at(Kind::Identifier)) {
        error(kw, "expected a lens statement, found " + describe(kw) + expected_one_of("", kLensItems));
        advance();
        skip_to(kLensItems);
        continue;
      }
      auto once = [&](bool& seen) {
        if (seen) error(kw, "`" + std::string(kw.text) + "` is given twice in this lens");
        seen = true;
      };
      if (kw.text == "source") {
        once(seen_source);
        advance();
        if (at(Kind::String)) out.lens.source = advance().value;
        else error(cur(), "expected the source as a string, e.g. source \"US 2854889\"");
      } else if (kw.text == "units") {
        once(seen_units);
        advance();
        bool ok = false;
        if (at(Kind::Identifier))
          for (const auto& u : kLengthUnits)
            if (cur().text == u.name && u.name != "um") {
              unit_mm_ = u.mm;
              ok = true;
            }
        if (!ok) error(cur(), "expected a length unit after `units`: mm, cm, m or in");
        if (seen_surface) error(kw, "`units` must come before the first surface (it applies to what follows)", 5);
        if (!at(Kind::End) && !at(Kind::RBrace)) advance();
      } else if (kw.text == "sensor") {
        once(seen_sensor);
        advance();
        auto w = length("the sensor width");
        if (w && is_word("x")) {
          advance();
          auto h = length("the sensor height");
          if (h) out.lens.sensor = {*w, *h};
        } else if (w) {
          error(cur(), "expected `x` between sensor width and height, e.g. sensor 36 x 24");
        }
      } else if (kw.text == "focus") {
        // focus infinity | focus DISTANCE: the sensor goes to the paraxial image of an object
        // that far in front of the first vertex (replacing the last thickness).
        once(seen_focus);
        advance();
        focus_loc_ = loc(cur());
        if (is_word("infinity")) {
          advance();
          focus_ = INFINITY;
        } else if (auto d = length("the object distance (or `infinity`)")) {
          if (!(*d > 0)) error(toks_[pos_ - 1], "the focus distance must be positive (in front of the first vertex)");
          else focus_ = *d;
        } else {
          skip_to(kLensItems);
        }
      } else if (kw.text == "zoom") {
        once(seen_zoom);
        advance();
        if (seen_surface) error(kw, "declare the zoom positions before the first surface", 4);
        auto names = name_list("zoom positions", {});
        if (names) {
          for (auto& [n, t] : *names) {
            if (std::find(out.lens.zoom_positions.begin(), out.lens.zoom_positions.end(), n) !=
                out.lens.zoom_positions.end())
              error(t, "zoom position " + quote(n) + " is declared twice");
            out.lens.zoom_positions.push_back(n);
          }
          if (out.lens.zoom_positions.size() == 1)
            error(kw, "a zoom lens has at least two positions; leave `zoom` out for a fixed lens", 4);
        } else {
          skip_to(kLensItems);
        }
      } else if (kw.text == "surface" || kw.text == "stop") {
        seen_surface = true;
        if (int(out.lens.surfaces.size()) >= kMaxSurfaces) {
          error(kw, "too many surfaces (at most " + std::to_string(kMaxSurfaces) + ")");
          skip_block_after_keyword();
          continue;
        }
        parse_surface(out.lens, map);
      } else {
        error(kw, "unknown lens statement " + quote(kw.text) + expected_one_of(kw.text, kLensItems));
        advance();
        skip_to(kLensItems);
      }
    }
    expect(Kind::RBrace, "to close the lens block");
  }

  void skip_block_after_keyword() {
    advance();
    if (at(Kind::LBrace)) skip_block();
  }

  // medium: air | NAME | [NAME] nd/vd | [NAME] index N | [NAME] sellmeier B b1 b2 b3 C c1 c2 c3
  std::optional<Medium> medium() {
    std::string label;
    bool has_label = false;
    const Token start = cur();
    if (is_word("air")) {
      advance();
      return make_air();
    }
    if (at(Kind::String) || (at(Kind::Identifier) && cur().text != "index" && cur().text != "sellmeier")) {
      const Token& t = advance();
      label = t.kind == Kind::String ? t.value : std::string(t.text);
      has_label = true;
      // A bare name is a catalog glass, of any maker, or qualified: OHARA:S-BAH11.
      if (!at(Kind::Number) && !is_word("index") && !is_word("sellmeier")) {
        Medium m;
        if (make_catalog(label, m)) return m;
        std::string msg = unknown_glass_message(label) +
                          "; for a glass that is in no bundled catalog give its numbers: " +
                          (is_ident(label) ? label : "\"" + label + "\"") + " 1.691/54.8 (nd/Vd)";
        error(t, msg);
        return std::nullopt;
      }
    }
    if (at(Kind::Number)) {
      const Token& nt = cur();
      auto nd = number("nd");
      if (!at(Kind::Slash)) {
        error(cur(), "expected '/' and the Abbe number after nd " + quote(nt.text) +
                         ", e.g. 1.691/54.8; for a fixed index write `index " + std::string(nt.text) + "`");
        return std::nullopt;
      }
      advance();
      auto vd = number("the Abbe number Vd");
      if (!nd || !vd) return std::nullopt;
      return make_abbe(*nd, *vd, label);
    }
    if (is_word("index")) {
      advance();
      auto n = number("the refractive index");
      if (!n) return std::nullopt;
      if (*n == 1.0 && !has_label) return make_air();
      return make_constant(*n, label);
    }
    if (is_word("sellmeier")) {
      advance();
      std::array<double, 3> B{}, C{};
      for (auto [letter, arr] : {std::pair{"B", &B}, std::pair{"C", &C}}) {
        if (!is_word(letter)) {
          error(cur(), std::string("expected `") + letter +
                           "` and three coefficients: sellmeier B b1 b2 b3 C c1 c2 c3 (λ in µm)");
          return std::nullopt;
        }
        advance();
        for (auto& v : *arr) {
          auto x = number(std::string("a Sellmeier ") + letter + " coefficient");
          if (!x) return std::nullopt;
          v = *x;
        }
      }
      return make_sellmeier(B, C, label);
    }
    error(start, "expected a medium: air, a catalog glass (N-BK7), nd/Vd (1.5168/64.17), `index N` or "
                 "`sellmeier B ... C ...`; found " +
                     describe(start));
    return std::nullopt;
  }
  static bool is_ident(std::string_view s) {
    if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
    return std::all_of(s.begin(), s.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == ':';
    });
  }

  // thickness: LENGTH | [LENGTH, ...] | [NAME LENGTH, ...]
  std::optional<std::vector<double>> thickness(const LensSystem& lens) {
    if (!at(Kind::LBracket)) {
      auto t = length("the thickness");
      if (!t) return std::nullopt;
      return std::vector<double>{*t};
    }
    const Token open = advance();
    if (lens.zoom_positions.empty()) {
      error(open, "a list of thicknesses needs zoom positions: declare `zoom [wide, tele]` in the lens first");
    }
    std::vector<double> values(lens.zoom_positions.size(), NAN);
    std::vector<double> positional;
    bool named = false, any = false;
    while (!at(Kind::RBracket)) {
      if (at(Kind::Identifier)) {
        const Token& n = advance();
        named = true;
        int z = lens.zoom_index(std::string(n.text));
        auto v = length("the thickness at zoom position " + quote(n.text));
        if (!v) return std::nullopt;
        if (z < 0) {
          std::string known;
          for (auto& p : lens.zoom_positions) known += " " + p;
          error(n,
                "unknown zoom position " + quote(n.text) + "; the lens declares:" + (known.empty() ? " none" : known));
        } else if (!std::isnan(values[size_t(z)])) {
          error(n, "zoom position " + quote(n.text) + " is given twice");
        } else {
          values[size_t(z)] = *v;
        }
      } else {
        auto v = length("a thickness");
        if (!v) return std::nullopt;
        positional.push_back(*v);
        if (positional.size() > size_t(kMaxZoomPositions)) {
          error(cur(), "list too long");
          return std::nullopt;
        }
      }
      any = true;
      if (at(Kind::Comma)) advance();
      else if (!at(Kind::RBracket)) {
        error(cur(), "expected ',' or ']' in the thickness list, found " + describe(cur()));
        return std::nullopt;
      }
    }
    advance();
    if (!any) {
      error(open, "empty thickness list");
      return std::nullopt;
    }
    if (named && !positional.empty()) {
      error(open, "mix of named and unnamed thicknesses: name every value (`[wide 10, tele 2]`) or none");
      return std::nullopt;
    }
    if (!named) {
      if (!lens.zoom_positions.empty() && positional.size() != lens.zoom_positions.size())
        error(open, std::to_string(positional.size()) + " thicknesses for " +
                        std::to_string(lens.zoom_positions.size()) + " zoom positions: give one per position");
      return positional;
    }
    for (size_t z = 0; z < values.size(); ++z)
      if (std::isnan(values[z])) {
        error(open, "no thickness for zoom position '" + lens.zoom_positions[z] + "'");
        return std::nullopt;
      }
    return values;
  }

  void parse_surface(LensSystem& lens, SourceMap& map) {
    const Token kw = advance();
    const bool is_stop = kw.text == "stop";
    Surface s;
    s.loc = loc(kw);
    s.is_stop = is_stop;
    SurfaceFieldLocs f;
    const int index = int(lens.surfaces.size()) + 1;
    if (!expect(Kind::LBrace, "after `" + std::string(kw.text) + "`")) {
      skip_to(kLensItems);
      return;
    }
    std::optional<double> radius;
    bool flat = false, have_medium = false, have_semi = false, have_asphere = false;
    std::optional<char> cylinder;
    std::vector<std::string_view> seen;
    bool had_unknown = false; // a misspelt property: do not also report it as missing
    while (!at(Kind::RBrace) && !at(Kind::End) && !too_many_errors()) {
      const Token it = cur();
      if (!at(Kind::Identifier)) {
        error(it, "expected a surface property, found " + describe(it) + expected_one_of("", kSurfaceItems));
        advance();
        skip_to(kSurfaceItems);
        continue;
      }
      if (std::find(kSurfaceItems.begin(), kSurfaceItems.end(), it.text) == kSurfaceItems.end()) {
        error(it, "unknown surface property " + quote(it.text) + expected_one_of(it.text, kSurfaceItems));
        had_unknown = true;
        advance();
        skip_to(kSurfaceItems);
        continue;
      }
      if (std::find(seen.begin(), seen.end(), it.text) != seen.end())
        error(it, "`" + std::string(it.text) + "` is given twice for surface " + std::to_string(index));
      seen.push_back(it.text);
      advance();
      bool ok = true;
      if (it.text == "radius") {
        f.radius = loc(cur());
        radius = length("the radius");
        ok = radius.has_value();
      } else if (it.text == "flat") {
        flat = true;
        f.radius = loc(it);
      } else if (it.text == "cylinder") {
        if (is_word("x") || is_word("y")) cylinder = advance().text[0];
        else {
          error(cur(), "expected the cylinder axis: `cylinder x` (straight along x, curved in y) or `cylinder y`");
          ok = false;
        }
      } else if (it.text == "conic" || it.text[0] == 'a') {
        auto v = number(it.text == "conic" ? "the conic constant" : "an aspheric coefficient");
        ok = v.has_value();
        if (v) {
          have_asphere = true;
          // Coefficient A_2k has units length^(1-2k): rescale from the file's unit to mm.
          if (it.text == "conic") s.asphere.conic = *v;
          else {
            int k = it.text == "a4" ? 2 : it.text == "a6" ? 3 : it.text == "a8" ? 4 : 5;
            s.asphere.a[size_t(k - 2)] = *v * std::pow(unit_mm_, 1 - 2 * k);
          }
        }
      } else if (it.text == "thickness") {
        f.thickness = loc(cur());
        auto t = thickness(lens);
        ok = t.has_value();
        if (t) s.thickness = *t;
      } else if (it.text == "medium") {
        f.medium = loc(cur());
        auto m = medium();
        ok = m.has_value();
        if (m) {
          s.medium = *m;
          have_medium = true;
        }
      } else if (it.text == "semi_aperture") {
        f.semi_aperture = loc(cur());
        auto v = length("the semi-aperture");
        ok = v.has_value();
        if (v) {
          s.semi_aperture = *v;
          have_semi = true;
        }
      } else if (it.text == "coating") {
        ok = coating(s.coating);
      } else if (it.text == "iris") {
        if (!is_stop) error(it, "only the aperture stop has an iris: write it in `stop { ... }`", 4);
        ok = iris(s.iris);
      }
      if (!ok) skip_to(kSurfaceItems);
    }
    expect(Kind::RBrace, "to close surface " + std::to_string(index));

    // Shape from the properties given.
    const std::string which = "surface " + std::to_string(index);
    if (radius && flat) error(kw, which + " has both `radius` and `flat`: keep one");
    if (!radius && !flat && !is_stop && !have_asphere && !had_unknown)
      error(kw, which + " needs a shape: `radius R` (mm, + when convex towards the object) or `flat`");
    if (radius && *radius == 0) {
      diag_.error(f.radius.line, f.radius.column,
                  "radius 0 does not describe a curved surface; write `flat` for a plane");
    }
    s.radius = radius.value_or(0.0);
    if (have_asphere) {
      if (cylinder) error(kw, which + ": a cylinder cannot also be an even asphere (conic / a4..a10)");
      s.shape = SurfaceShape::Asphere;
    } else if (cylinder) {
      if (!radius) error(kw, which + ": a cylinder needs `radius R` for its curved direction");
      s.shape = *cylinder == 'x' ? SurfaceShape::CylinderX : SurfaceShape::CylinderY;
    } else if (radius && *radius != 0) {
      s.shape = SurfaceShape::Spherical;
    } else {
      s.shape = SurfaceShape::Flat;
      s.radius = 0;
    }
    if (s.thickness.empty() && std::find(seen.begin(), seen.end(), "thickness") == seen.end() && !had_unknown)
      error(kw,
            which + " needs `thickness T`: the axial distance to the next surface (or to the sensor, for the last)");
    if (!have_medium) {
      if (is_stop) s.medium = lens.medium_before(int(lens.surfaces.size()));
      else if (std::find(seen.begin(), seen.end(), "medium") == seen.end() && !had_unknown)
        error(kw, which + " needs `medium M`: what follows it (air, a glass name, nd/Vd)");
    }
    if (!have_semi && std::find(seen.begin(), seen.end(), "semi_aperture") == seen.end() && !had_unknown)
      error(kw, which + " needs `semi_aperture R`: the clear radius in mm");
    if (multi_coating_) // `coating multi`: fitted to this surface's glass, known now
      s.coating = multi_layer_coating(multi_design_nm_, multi_substrate_nd(lens, s));
    multi_coating_ = false;
    lens.surfaces.push_back(std::move(s));
    map.surfaces.push_back(f);
  }

  // coating none | coating quarter_wave [index N] [at WAVELENGTH] | coating multi [at WAVELENGTH]
  //   | coating layers INDEX THICKNESS, INDEX THICKNESS, ...   (air side first; thickness in nm or um)
  bool coating(Coating& c) {
    if (is_word("none")) {
      advance();
      c = Coating{};
      multi_coating_ = false;
      return true;
    }
    multi_coating_ = false;
    if (is_word("layers")) return coating_layers(c);
    const bool multi = is_word("multi");
    if (!multi && !is_word("quarter_wave")) {
      error(cur(), "expected `coating none`, `coating quarter_wave [index 1.38] [at 550 nm]`, `coating multi [at "
                   "550 nm]` or `coating layers 1.38 99.6 nm, 2.05 134.1 nm, ...`");
      return false;
    }
    advance();
    c = quarter_wave_coating();
    if (!multi && is_word("index")) {
      advance();
      auto n = number("the coating index");
      if (!n) return false;
      c.index = *n;
    }
    if (is_word("at")) {
      advance();
      auto l = wavelength("the coating design wavelength");
      if (!l) return false;
      c.design_wavelength_nm = *l;
    }
    multi_coating_ = multi, multi_design_nm_ = c.design_wavelength_nm;
    if (multi) c = multi_layer_coating(c.design_wavelength_nm);
    return true;
  }

  // The glass side of the surface being parsed (after the surfaces before it).
  static double multi_substrate_nd(const LensSystem& lens, const Surface& s) {
    const Medium& before = lens.medium_before(int(lens.surfaces.size()));
    if (before.is_air() == s.medium.is_air()) return 1.52;
    return before.is_air() ? s.medium.nd() : before.nd();
  }
  bool multi_coating_ = false;
  double multi_design_nm_ = 550;

  // The films of `coating layers`: index and physical thickness, separated by commas.
  bool coating_layers(Coating& c) {
    advance();
    c = Coating{};
    c.present = true;
    do {
      if (!c.layers.empty()) advance(); // the comma
      const Token& at_index = cur();
      auto n = number("a coating layer's refractive index");
      if (!n) return false;
      if (!(*n >= 1.0 && *n < 10.0)) {
        error(at_index, "a coating layer's refractive index must be in [1, 10), got " + std::string(at_index.text));
        return false;
      }
      const Token& at_thickness = cur();
      auto d = wavelength("a coating layer's thickness (nm or um)");
      if (!d) return false;
      if (!(*d >= 0.0 && *d <= 1e5)) {
        error(at_thickness,
              "a coating layer's thickness must be 0 to 100000 nm, got " + std::string(at_thickness.text));
        return false;
      }
      c.layers.push_back({*n, *d});
      if (c.layers.size() > 64) {
        error(at_index, "a coating has at most 64 layers");
        return false;
      }
    } while (at(Kind::Comma));
    return true;
  }

  // iris circular | iris N blades [rotation ANGLE]
  bool iris(Iris& ir) {
    if (is_word("circular")) {
      advance();
      ir = Iris{};
      return true;
    }
    auto n = integer("the number of iris blades");
    if (!n) return false;
    if (!is_word("blades")) {
      error(cur(), "expected `blades` after the count, e.g. iris 6 blades rotation 15 deg");
      return false;
    }
    advance();
    ir.blades = int(std::clamp<long>(*n, -1, 1000));
    if (is_word("rotation")) {
      advance();
      auto a = angle("the iris rotation");
      if (!a) return false;
      ir.rotation_deg = *a;
    }
    return true;
  }

  // ---- scene --------------------------------------------------------------------------------
  void parse_scene(LensFile& out, SourceMap& map) {
    advance(); // scene
    if (!expect(Kind::LBrace, "to open the scene block")) {
      skip_to_top_level();
      return;
    }
    Scene& sc = out.scene;
    std::vector<std::string_view> seen;
    while (!at(Kind::RBrace) && !at(Kind::End) && !too_many_errors()) {
      const Token kw = cur();
      if (!at(Kind::Identifier) || std::find(kSceneItems.begin(), kSceneItems.end(), kw.text) == kSceneItems.end()) {
        error(kw, "unknown scene setting " + describe(kw) + expected_one_of(kw.text, kSceneItems));
        advance();
        skip_to(kSceneItems);
        continue;
      }
      if (std::find(seen.begin(), seen.end(), kw.text) != seen.end())
        error(kw, "`" + std::string(kw.text) + "` is given twice in the scene");
      seen.push_back(kw.text);
      advance();
      bool ok = true;
      if (kw.text == "degree") {
        map.scene_degree = loc(cur());
        auto d = integer("the degree");
        ok = d.has_value();
        if (d) sc.degree = int(std::clamp<long>(*d, -1, 1000));
      } else if (kw.text == "wavelength") {
        auto l = wavelength("the wavelength");
        ok = l.has_value();
        if (l) sc.lambda_nm = *l;
      } else if (kw.text == "band") {
        map.scene_band = loc(cur());
        auto lo = wavelength("the shortest wavelength");
        ok = lo.has_value() && is_word("to");
        if (lo && !ok) error(cur(), "expected `to` in the band, e.g. band 440 nm to 660 nm");
        if (ok) {
          advance();
          auto hi = wavelength("the longest wavelength");
          ok = hi.has_value();
          if (hi) {
            sc.lambda_min_nm = *lo;
            sc.lambda_max_nm = *hi;
          }
        }
      } else if (kw.text == "vary") {
        auto v = name_list("varying inputs", {"wavelength", "zoom"});
        ok = v.has_value();
        if (v) {
          sc.vary_wavelength = sc.vary_zoom = false;
          for (auto& [n, t] : *v) {
            if (n == "wavelength") sc.vary_wavelength = true;
            if (n == "zoom") {
              sc.vary_zoom = true;
              map.scene_zoom = loc(t);
            }
          }
        }
      } else if (kw.text == "zoom") {
        map.scene_zoom = loc(cur());
        if (at(Kind::Identifier)) {
          zoom_name_ = std::string(advance().text);
        } else {
          auto z = integer("the zoom position");
          ok = z.has_value();
          if (z) sc.zoom = int(std::clamp<long>(*z, -1, 1000000));
        }
      } else if (kw.text == "paths") {
        auto v = name_list("paths", {"image", "ghosts"});
        ok = v.has_value();
        if (v) {
          sc.image_path = sc.ghosts = false;
          for (auto& [n, t] : *v) (n == "image" ? sc.image_path : sc.ghosts) = true;
        }
      } else if (kw.text == "outputs") {
        auto v = name_list("outputs", {"sensor", "sensor_direction", "stop_passes", "transmittance", "jacobian"});
        ok = v.has_value();
        if (v) {
          sc.out_sensor_direction = sc.out_stop_passes = sc.out_transmittance = sc.out_jacobian = false;
          for (auto& [n, t] : *v) {
            if (n == "sensor_direction") sc.out_sensor_direction = true;
            if (n == "stop_passes") sc.out_stop_passes = true;
            if (n == "transmittance") sc.out_transmittance = true;
            if (n == "jacobian") sc.out_jacobian = true;
          }
        }
      } else if (kw.text == "tolerance" || kw.text == "ghost_threshold") {
        auto v = number(kw.text == "tolerance" ? "the tolerance" : "the ghost threshold");
        ok = v.has_value();
        if (v) (kw.text == "tolerance" ? sc.tolerance : sc.ghost_threshold) = *v;
      } else if (kw.text == "inputs") {
        if (is_word("pupil") || is_word("vertex")) sc.parameterization = std::string(advance().text);
        else {
          error(cur(), "expected `inputs pupil` (entrance pupil) or `inputs vertex` (first surface)");
          ok = false;
        }
      }
      if (!ok) skip_to(kSceneItems);
    }
    expect(Kind::RBrace, "to close the scene block");
  }

  void resolve_scene_zoom(LensFile& out, const SourceMap& map) {
    if (zoom_name_.empty()) return;
    int z = out.lens.zoom_index(zoom_name_);
    if (z < 0) {
      std::string known;
      for (auto& p : out.lens.zoom_positions) known += " " + p;
      diag_.error(map.scene_zoom.line, map.scene_zoom.column,
                  "unknown zoom position " + quote(zoom_name_) +
                      "; the lens declares:" + (known.empty() ? " none" : known),
                  int(zoom_name_.size()));
      return;
    }
    out.scene.zoom = z;
  }

public:
  std::optional<double> focus() const { return focus_; }
  const SourceLoc& focus_loc() const { return focus_loc_; }

private:
  std::vector<Token> toks_;
  std::optional<double> focus_;
  SourceLoc focus_loc_;
  size_t pos_ = 0;
  DiagnosticEngine& diag_;
  std::string file_;
  double unit_mm_ = 1.0;
  std::string zoom_name_;
};

} // namespace

LensFile parse_dsl(std::string_view text, const std::string& filename, const LoadOptions& options) {
  check_file_size(filename, text.size());
  DiagnosticEngine diag(filename, text);
  Parser parser(lex_dsl(text, diag), diag, filename);
  SourceMap map;
  LensFile file = parser.parse(map);
  diag.throw_if_errors();
  finish_lens(file, map, diag, options, parser.focus(), parser.focus_loc());
  return file;
}

} // namespace polyc::frontend
