// Recursive-descent evaluation of series expressions directly in Tps arithmetic.
#include "compiler/poly/expression.h"

#include <cctype>
#include <cmath>
#include <cstdlib>

namespace polyc::poly {
namespace {

class Parser {
public:
  Parser(const std::string& text, const std::vector<std::string>& vars, int degree)
      : text_(text), vars_(vars), table_(MonomialTable::get(static_cast<int>(vars.size()), degree)) {}

  Tps parse() {
    Tps r = expr();
    skip();
    if (pos_ < text_.size()) fail("unexpected `" + std::string(1, text_[pos_]) + "`; expected an operator or the end");
    return r.has_table() ? r : r + Tps(table_);
  }

private:
  [[noreturn]] void fail(const std::string& what) const { throw ExpressionError(what, static_cast<int>(pos_) + 1); }
  void skip() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  bool accept(char c) {
    skip();
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  Tps expr() {
    Tps r = term();
    for (;;) {
      if (accept('+')) r = r + term();
      else if (accept('-')) r = r - term();
      else return r;
    }
  }
  Tps term() {
    Tps r = factor();
    for (;;) {
      if (accept('*')) r = r * factor();
      else if (accept('/')) {
        const std::size_t at = pos_;
        Tps d = factor();
        if (d.constant_term() == 0.0) {
          pos_ = at;
          fail("division by a series whose constant part is 0");
        }
        r = r / d;
      } else return r;
    }
  }
  Tps factor() {
    if (accept('-')) return -factor();
    if (accept('+')) return factor();
    return power();
  }
  Tps power() {
    Tps base = primary();
    if (!accept('^')) return base;
    const std::size_t at = pos_;
    Tps e = factor();
    if (e.has_table() && !(e - e.constant_term()).is_zero()) {
      pos_ = at;
      fail("the exponent must be a constant");
    }
    return call([&] { return pow(base, e.constant_term()); }, at);
  }
  template <class F> Tps call(F f, std::size_t at) {
    try {
      return f();
    } catch (const TpsError& e) {
      pos_ = at;
      fail(e.what());
    }
  }
  Tps primary() {
    skip();
    if (pos_ >= text_.size()) fail("unexpected end; expected a number, a variable or `(`");
    const char c = text_[pos_];
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      const char* begin = text_.c_str() + pos_;
      char* end = nullptr;
      const double v = std::strtod(begin, &end);
      if (end == begin) fail("bad number");
      pos_ += static_cast<std::size_t>(end - begin);
      return Tps(v);
    }
    if (accept('(')) {
      Tps r = expr();
      if (!accept(')')) fail("expected `)`");
      return r;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      const std::size_t at = pos_;
      while (pos_ < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_'))
        ++pos_;
      const std::string name = text_.substr(at, pos_ - at);
      for (std::size_t v = 0; v < vars_.size(); ++v)
        if (vars_[v] == name) return Tps::variable(table_, static_cast<int>(v));
      if (accept('(')) {
        Tps arg = expr();
        if (!accept(')')) fail("expected `)` after the argument of " + name);
        using Fn = Tps (*)(const Tps&);
        static const std::pair<const char*, Fn> functions[] = {{"sqrt", &sqrt}, {"exp", &exp}, {"log", &log},
                                                               {"sin", &sin},   {"cos", &cos}, {"atan", &atan}};
        for (const auto& f : functions) // (clang 14 cannot capture a structured binding)
          if (name == f.first) return call([&] { return f.second(arg); }, at);
        pos_ = at;
        fail("unknown function `" + name + "`; expected sqrt, exp, log, sin, cos or atan");
      }
      pos_ = at;
      std::string known;
      for (const auto& v : vars_) known += (known.empty() ? "" : ", ") + v;
      fail("unknown variable `" + name + "`; the variables are " + known);
    }
    fail("unexpected `" + std::string(1, c) + "`; expected a number, a variable or `(`");
  }

  const std::string& text_;
  const std::vector<std::string>& vars_;
  std::shared_ptr<const MonomialTable> table_;
  std::size_t pos_ = 0;
};

} // namespace

Tps parse_series(const std::string& expression, const std::vector<std::string>& variables, int degree) {
  if (variables.empty()) throw ExpressionError("no variables given", 0);
  return Parser(expression, variables, degree).parse();
}

} // namespace polyc::poly
