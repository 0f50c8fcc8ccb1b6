// CSV reading and writing of ray tables, with messages that point at the offending cell.
#include "compiler/optics/ray_csv.h"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <optional>

namespace polyc::optics {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

[[noreturn]] void fail(const std::string& source, int line, int column, const std::string& message) {
  throw RayCsvError(source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": error: " + message);
}


} // namespace

std::vector<CsvCell> split_csv_line(const std::string& line) {
  std::vector<CsvCell> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::string raw = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto lead = raw.find_first_not_of(" \t");
    cells.push_back({trim(raw), int(start + (lead == std::string::npos ? 0 : lead)) + 1});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

bool csv_line_is_blank(const std::string& line) {
  const std::string t = trim(line);
  return t.empty() || t[0] == '#';
}

RayTable read_ray_csv(std::istream& in, const std::string& source) {
  RayTable table;
  std::string line;
  int number = 0;
  // Header: find the column of each name.
  std::array<int, 5> index{-1, -1, -1, -1, -1}; // x y dx dy lambda_nm
  static const std::array<const char*, 5> names{"x", "y", "dx", "dy", "lambda_nm"};
  bool header = false;
  while (!header && std::getline(in, line)) {
    ++number;
    if (csv_line_is_blank(line)) continue;
    const auto cells = split_csv_line(line);
    for (std::size_t c = 0; c < cells.size(); ++c)
      for (std::size_t k = 0; k < names.size(); ++k)
        if (cells[c].text == names[k]) {
          if (index[k] >= 0) fail(source, number, cells[c].column, std::string("duplicate column '") + names[k] + "'");
          index[k] = int(c);
        }
    for (int k = 0; k < 4; ++k)
      if (index[k] < 0)
        fail(source, number, 1,
             std::string("the header line lacks column '") + names[k] + "' (expected x,y,dx,dy[,lambda_nm])");
    header = true;
  }
  if (!header) fail(source, number + 1, 1, "empty ray table: expected a header line x,y,dx,dy[,lambda_nm]");
  table.has_lambda = index[4] >= 0;
  int needed = 0;
  for (int i : index) needed = std::max(needed, i + 1);

  while (std::getline(in, line)) {
    ++number;
    if (csv_line_is_blank(line)) continue;
    const auto cells = split_csv_line(line);
    if (int(cells.size()) < needed)
      fail(source, number, int(line.size()) + 1,
           "row has " + std::to_string(cells.size()) + " columns, the header needs " + std::to_string(needed));
    std::array<double, 5> v{};
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (index[k] < 0) continue;
      const CsvCell& cell = cells[std::size_t(index[k])];
      char* end = nullptr;
      errno = 0;
      v[k] = std::strtod(cell.text.c_str(), &end);
      if (cell.text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v[k]))
        fail(source, number, cell.column,
             std::string("column '") + names[k] + "': expected a finite number, got '" + cell.text + "'");
    }
    if (table.has_lambda && !(v[4] > 0))
      fail(source, number, cells[std::size_t(index[4])].column, "lambda_nm must be positive");
    RayRow row;
    row.ray = {v[0], v[1], v[2], v[3], +1};
    row.lambda_nm = v[4];
    row.line = number;
    table.rows.push_back(row);
  }
  return table;
}

RayTable read_ray_csv_file(const std::string& path) {
  if (path == "-") return read_ray_csv(std::cin, "<stdin>");
  std::ifstream in(path);
  if (!in) throw RayCsvError(path + ": error: cannot open the ray table");
  return read_ray_csv(in, path);
}

RayCsvWriter::RayCsvWriter(std::ostream& out, std::vector<std::string> extra_columns)
    : out_(out), extra_count_(extra_columns.size()) {
  out_ << "x,y,dx,dy";
  for (const auto& c : extra_columns) out_ << ',' << c;
  out_ << ",status\n";
}

namespace {
void put(std::ostream& out, double v) {
  if (std::isnan(v)) {
    out << "nan";
    return;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  out << buf;
}
} // namespace

void RayCsvWriter::write(const Ray<double>& ray, const std::string& status, const std::vector<double>& extra) {
  put(out_, ray.x);
  out_ << ',';
  put(out_, ray.y);
  out_ << ',';
  put(out_, ray.dx);
  out_ << ',';
  put(out_, ray.dy);
  for (std::size_t i = 0; i < extra_count_; ++i) {
    out_ << ',';
    put(out_, i < extra.size() ? extra[i] : std::nan(""));
  }
  out_ << ',' << status << '\n';
}

} // namespace polyc::optics
