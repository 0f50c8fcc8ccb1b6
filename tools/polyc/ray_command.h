// What `polyc trace`, `polyc eval` and `polyc info` share: loading the lens, choosing the zoom
// position and the input plane, building the image path, and the ray table in and out.
// Header-only: the commands are the only users.
#pragma once
#include "commands.h"
#include "lens_input.h"

#include "compiler/optics/ray_csv.h"
#include "compiler/paths/light_paths.h"
#include "frontend/load.h"

#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

namespace polyc::cli {

struct RayCommandOptions {
  LoadFlags load; // --repair, --focus
  std::string lens, format, rays, output = "-", zoom;
  double input_plane = 0.0; // mm in front of the first vertex
  double lambda_nm = 587.56;
};

// LENS, --format, --zoom, --lambda; with_rays adds --rays, -o, --input-plane.
inline void add_ray_command_options(CLI::App& sub, RayCommandOptions& o, bool with_rays) {
  sub.add_option("lens", o.lens, "lens file: .lens, .fx, .dat, .zmx")->required();
  sub.add_option("--format", o.format, "input format when the extension does not tell: lens | fx | dat | zmx")
      ->check(CLI::IsMember({"lens", "fx", "dat", "zmx"}));
  sub.add_option("--zoom", o.zoom, "zoom position: its name or 0-based index (default: the first)");
  add_load_options(sub, o.load);
  sub.add_option("--lambda", o.lambda_nm, "wavelength in nm (rows with a lambda_nm column override it)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  if (!with_rays) return;
  sub.add_option("--rays", o.rays, "input CSV with a header: x,y,dx,dy[,lambda_nm] ('-': standard input)")->required();
  sub.add_option("-o,--output", o.output, "output CSV: x,y,dx,dy,status ('-': standard output)")->capture_default_str();
  sub.add_option("--input-plane", o.input_plane,
                 "the rays are given at a plane this many mm in front of the first vertex (default: at it)")
      ->capture_default_str();
}


// The zoom position index from a name or a number (default: the first); -1 (with a message)
// when there is none such.
inline int zoom_index_for(const LensSystem& lens, const std::string& zoom, const char* command) {
  if (zoom.empty()) return 0;
  try {
    return driver::zoom_position(lens, zoom);
  } catch (const std::invalid_argument& e) {
    std::cerr << "polyc " << command << ": error: " << e.what() << "\n";
    return -1;
  }
}

// What trace and eval start from: the lens, its zoom position and the ray table.
struct RayInput {
  LensFile file;
  int zoom = 0;
  optics::RayTable table;
};

// Loads all three; on failure prints the diagnostic and returns the exit code in `status`.
inline std::optional<RayInput> load_ray_input(const RayCommandOptions& o, const char* command, int& status,
                                              driver::Instrumentation* hook = nullptr) {
  auto file = load_lens_file(o.lens, o.format, hook, o.load);
  status = kError;
  if (!file) return std::nullopt;
  RayInput in{std::move(*file), 0, {}};
  in.zoom = zoom_index_for(in.file.lens, o.zoom, command);
  status = kUsage;
  if (in.zoom < 0) return std::nullopt;
  status = kError;
  try {
    in.table = optics::read_ray_csv_file(o.rays);
  } catch (const optics::RayCsvError& e) {
    std::cerr << e.what() << "\n";
    return std::nullopt;
  }
  status = kOk;
  return in;
}

// The image path from the input plane to the sensor.
inline paths::LightPath image_path_for(const LensSystem& lens, const RayCommandOptions& o, int zoom) {
  paths::PathOptions options;
  options.entrance_z = -o.input_plane;
  options.zoom = zoom;
  return paths::image_path(lens, options);
}

// The output stream: a file or standard output.
class OutputStream {
public:
  explicit OutputStream(const std::string& path) {
    if (path != "-") {
      file_ = std::make_unique<std::ofstream>(path);
      if (!*file_) throw std::runtime_error("cannot write '" + path + "'");
    }
  }
  std::ostream& get() { return file_ ? *file_ : std::cout; }

private:
  std::unique_ptr<std::ofstream> file_;
};

} // namespace polyc::cli
