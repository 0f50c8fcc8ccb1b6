// Ray tables as CSV, shared by `polyc trace` and `polyc eval`: input columns x,y,dx,dy[,lambda_nm]
// (a header line names them, in any order; other columns are ignored), output x,y,dx,dy, any extra
// columns a caller adds (T, stop1_x, ...), then status.
#pragma once
#include "compiler/optics/ray.h"

#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

namespace polyc::optics {

// One comma-separated cell, trimmed, and the 1-based column where it starts (for messages);
// the ray and camera sample tables read their cells with it.
struct CsvCell {
  std::string text;
  int column;
};
std::vector<CsvCell> split_csv_line(const std::string& line);
// Blank lines and '#' comments carry no row.
bool csv_line_is_blank(const std::string& line);

// "FILE:LINE:COL: message", ready to print.
struct RayCsvError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RayRow {
  Ray<double> ray;      // direction +1: input rays travel towards the lens
  double lambda_nm = 0; // only when the table has a lambda_nm column
  int line = 0;         // 1-based line in the input, for messages
};

struct RayTable {
  bool has_lambda = false;
  std::vector<RayRow> rows;
};

// Reads a table; blank lines and lines starting with '#' are skipped. Throws RayCsvError naming
// `source` (the file name, or "<stdin>") on a missing column, a malformed number or a short row.
RayTable read_ray_csv(std::istream& in, const std::string& source);
RayTable read_ray_csv_file(const std::string& path); // "-" reads standard input

// Writes the header on construction, one row per write(). Numbers round-trip (17 significant
// digits); a failed ray's NaN components print as "nan" next to its status.
class RayCsvWriter {
public:
  explicit RayCsvWriter(std::ostream& out, std::vector<std::string> extra_columns = {});
  void write(const Ray<double>& ray, const std::string& status, const std::vector<double>& extra = {});

private:
  std::ostream& out_;
  std::size_t extra_count_;
};

} // namespace polyc::optics
