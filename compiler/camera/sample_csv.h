// Camera sample tables as CSV (`polyc camera --rays`): columns x_sensor,y_sensor,u,v[,lambda_nm]
// named by a header line in any order; messages point at FILE:LINE:COL.
#pragma once
#include "compiler/camera/camera.h"

#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

namespace polyc::camera {

struct SampleCsvError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SampleTable {
  bool has_lambda = false;
  std::vector<CameraSample> rows; // lambda_nm = 0 where the table has no lambda_nm column
};

// The names of the two position columns: the sensor point (polyc camera) or the scene point
// (polyc light-trace: x_object, y_object); the row's first two values either way.
struct SampleColumns {
  const char* x = "x_sensor";
  const char* y = "y_sensor";
};
SampleTable read_sample_csv(std::istream& in, const std::string& source, const SampleColumns& columns = {});
SampleTable read_sample_csv_file(const std::string& path, const SampleColumns& columns = {}); // "-": stdin

} // namespace polyc::camera
