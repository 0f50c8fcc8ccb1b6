// `polyc series`: print the truncated Taylor expansion of an expression (the Tps algebra at work).
#include "commands.h"

#include "compiler/poly/expression.h"
#include "compiler/poly/print.h"
#include "frontend/text_util.h"

#include <iostream>
#include <sstream>

namespace {
using namespace polyc;

POLYC_COMMAND("series", "Print the truncated Taylor expansion of an expression around 0", [](CLI::App& sub) {
  struct Options {
    std::string expression, vars = "x,y,dx,dy", format = "text", at;
    int degree = 3;
  };
  auto o = std::make_shared<Options>();
  sub.add_option("expression", o->expression, "e.g. '1/sqrt(1-dx^2-dy^2)'")->required();
  sub.add_option("--vars", o->vars, "comma-separated variable names")->capture_default_str();
  sub.add_option("--degree,-d", o->degree, "truncation degree 0..15")->capture_default_str()->check(CLI::Range(0, 15));
  sub.add_option("--format", o->format, "text | csv | json")
      ->capture_default_str()
      ->check(CLI::IsMember({"text", "csv", "json"}));
  sub.add_option("--at", o->at, "also evaluate at a comma-separated point");
  return [o]() -> int {
    const auto names = frontend::split_list(o->vars);
    if (names.empty() || names.size() > 8) {
      std::cerr << "polyc series: error: --vars needs 1 to 8 names\n";
      return cli::kUsage;
    }
    poly::Tps series;
    try {
      series = poly::parse_series(o->expression, names, o->degree);
    } catch (const poly::ExpressionError& e) {
      std::cerr << "<expression>:1:" << e.column << ": error: " << e.what() << "\n  " << o->expression << "\n  "
                << std::string(e.column > 0 ? e.column - 1 : 0, ' ') << "^\n";
      return cli::kError;
    } catch (const poly::TpsError& e) {
      std::cerr << "polyc series: error: " << e.what() << "\n";
      return cli::kError;
    }
    std::vector<poly::Variable> inputs;
    for (const auto& n : names) inputs.push_back({n, 0.0, 1.0});
    const auto system = poly::to_poly_system(poly::TpsSystem({series}), "series", inputs, {"f"});
    if (o->format == "text") std::cout << poly::to_text(series, names);
    else if (o->format == "csv") poly::write_csv(std::cout, {system});
    else poly::write_json(std::cout, {system});
    if (!o->at.empty()) {
      std::vector<double> point;
      std::stringstream s(o->at);
      for (std::string item; std::getline(s, item, ',');) point.push_back(std::stod(item));
      if (point.size() != names.size()) {
        std::cerr << "polyc series: error: --at needs " << names.size() << " values\n";
        return cli::kUsage;
      }
      std::cout.precision(17);
      std::cout << "value " << series.evaluate(point.data()) << "\n";
    }
    return cli::kOk;
  };
});
} // namespace
