// How one compiled path's named inputs and outputs meet the renderer's ray batches. Shared by the
// interpreted, JIT and OpenCL evaluators, which differ only in what evaluates the polynomial.
#pragma once
#include "runtime/flare/path_evaluator.h"

#include <array>
#include <map>
#include <string>
#include <vector>

namespace polyc::flare {

struct PathBinding {
  struct Input {
    std::string name;
    double offset = 0, scale = 1; // the polynomial's normalization (the entrance disc for x, y)
  };
  PathInfo info;
  std::vector<Input> inputs;             // the path's inputs, in order
  std::vector<std::string> output_names; // and its outputs
  EntranceDisc disc;                     // x, y normalization: where the path was expanded
  std::vector<int> input_source;         // per input: 0..4 = x, y, dx, dy, lambda; -1: a fixed value
  // The direction inputs' coordinates: "dx" (the cosines themselves) or, for a path compiled with
  // a field map (polyc --field-map), the name of its x input ("theta_x", "stereo_x",
  // "equisolid_x"): sources 2 and 3 are then the batch's direction converted by
  // polyc_field_coordinates (ray_components).
  int field_map = 0;               // 0 cosines (dx, dy), 1 equidistant, 2 stereographic, 3 equisolid
  std::vector<double> input_fixed; // the value where input_source is -1
  std::size_t outputs = 0;
  int out_x = -1, out_y = -1, out_t = -1, out_cos[2] = {-1, -1};
  int out_stop_x[kMaxStopPasses] = {-1, -1, -1}, out_stop_y[kMaxStopPasses] = {-1, -1, -1};
  int out_margin[kMaxMargins] = {};       // info.margins of them: the validity outputs
  bool margin_aperture[kMaxMargins] = {}; // aperture<K>_<n> (margin 1 − v) or radicand<K>_<n> (v)

  // Inputs x, y, the direction as dx, dy or as one field map's pair (theta_x, theta_y /
  // stereo_x, stereo_y / equisolid_x, equisolid_y), optionally lambda (nm), others from `fixed`; outputs x, y (sensor),
  // stopK_x / stopK_y (K = 1..3), validity outputs aperture / domain / radicand<K>_<n> (at most
  // kMaxMargins) and optionally T, or T_refract with cos_r1 and cos_r2 (the path is
  // then split_reflectance). Throws std::invalid_argument naming the path
  // and what it cannot map.
  static PathBinding bind(const std::string& path, const std::vector<Input>& inputs,
                          const std::vector<std::string>& outputs, const std::map<std::string, double>& fixed = {});

  // The five ray components the inputs read (x, y, the direction in the path's coordinates, λ):
  // the batch's own arrays, the direction converted into `scratch` (2 n floats) where the path
  // takes field coordinates. Every evaluator reads its inputs through this.
  std::array<const float*, 5> ray_components(const RayBatch& rays, std::vector<float>& scratch) const;
  bool field_coordinates() const { return field_map != 0; }
  // The direction's x input as the path names it ("dx", "theta_x", "stereo_x", "equisolid_x").
  const char* field_input() const;

  // One pointer per output: the renderer's arrays for what it reads, `scratch` (n floats per
  // output) for the rest.
  std::vector<float*> route(const PathOutputs& out, float* scratch, std::size_t n) const;
  // After an evaluation: T = 1 where the path has none; the validity outputs read turned into
  // margins; valid = every output read is finite.
  void finish(const PathOutputs& out, std::size_t n) const;
};

// Validity outputs (compiler/paths walk.h: aperture<K>_<n>, domain<K>_<n>, order<K>_<n>,
// radicand<K>_<n>), and which of them are ratios, lost above 1 (aperture, domain: margin 1 − v)
// rather than values lost below 0 (order, radicand: margin v).
bool is_validity_output(const std::string& name);
bool is_ratio_validity(const std::string& name);

// The binding as text: the path, each input's source (a ray component or a fixed value) and
// normalization, which output feeds the sensor position, the stop passes and T.
std::string to_text(const PathBinding& binding);

} // namespace polyc::flare
