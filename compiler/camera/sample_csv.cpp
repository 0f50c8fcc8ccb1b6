// Reading camera sample tables: the header picks the columns, each cell must be a finite number.
#include "compiler/camera/sample_csv.h"

#include "compiler/optics/ray_csv.h"

#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>

namespace polyc::camera {
namespace {

[[noreturn]] void fail(const std::string& source, int line, int column, const std::string& message) {
  throw SampleCsvError(source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": error: " + message);
}


} // namespace

SampleTable read_sample_csv(std::istream& in, const std::string& source, const SampleColumns& columns) {
  const std::array<const char*, 5> names{columns.x, columns.y, "u", "v", "lambda_nm"};
  const std::string expected = std::string(columns.x) + "," + columns.y + ",u,v[,lambda_nm]";
  std::array<int, 5> index{-1, -1, -1, -1, -1};
  SampleTable table;
  std::string line;
  int number = 0;
  bool header = false;
  while (!header && std::getline(in, line)) {
    ++number;
    if (optics::csv_line_is_blank(line)) continue;
    const auto cells = optics::split_csv_line(line);
    for (std::size_t c = 0; c < cells.size(); ++c)
      for (std::size_t k = 0; k < names.size(); ++k)
        if (cells[c].text == names[k]) {
          if (index[k] >= 0) fail(source, number, cells[c].column, std::string("duplicate column '") + names[k] + "'");
          index[k] = int(c);
        }
    for (int k = 0; k < 4; ++k)
      if (index[k] < 0)
        fail(source, number, 1,
             std::string("the header line lacks column '") + names[k] + "' (expected " + expected + ")");
    header = true;
  }
  if (!header) fail(source, number + 1, 1, "empty sample table: expected a header line " + expected);
  table.has_lambda = index[4] >= 0;
  int needed = 0;
  for (int i : index) needed = std::max(needed, i + 1);
  while (std::getline(in, line)) {
    ++number;
    if (optics::csv_line_is_blank(line)) continue;
    const auto cells = optics::split_csv_line(line);
    if (int(cells.size()) < needed)
      fail(source, number, int(line.size()) + 1,
           "the row has " + std::to_string(cells.size()) + " cells, the header needs " + std::to_string(needed));
    double value[5] = {0, 0, 0, 0, 0};
    for (int k = 0; k < 5; ++k) {
      if (index[k] < 0) continue;
      const optics::CsvCell& cell = cells[std::size_t(index[k])];
      char* end = nullptr;
      const double v = std::strtod(cell.text.c_str(), &end);
      if (cell.text.empty() || *end != '\0' || !std::isfinite(v))
        fail(source, number, cell.column,
             std::string("'") + cell.text + "' is not a finite number (column " + names[std::size_t(k)] + ")");
      if (k == 4 && !(v > 0.0)) fail(source, number, cell.column, "lambda_nm must be positive (nm)");
      value[k] = v;
    }
    table.rows.push_back({value[0], value[1], value[2], value[3], value[4]});
  }
  return table;
}

SampleTable read_sample_csv_file(const std::string& path, const SampleColumns& columns) {
  if (path == "-") return read_sample_csv(std::cin, "<stdin>", columns);
  std::ifstream f(path);
  if (!f) throw SampleCsvError(path + ": error: cannot open the sample table");
  return read_sample_csv(f, path, columns);
}

} // namespace polyc::camera
