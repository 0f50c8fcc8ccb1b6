// Flare render throughput: one lens, all ghosts, the same scene and seed on each back end (CPU
// JIT, OpenCL/PoCL, exact tracing), reporting setup time (expansion, compilation), render wall
// and CPU time, and ghost samples (rays) per second; --field-maps repeats each back end with the
// paths in field-angle coordinates (the binding's per-ray conversion). Output: a markdown table.
#include "frontend/text_util.h"
#include "runtime/flare/renderer.h"
#include "tools/polyflare/flare_lens.h"

#include <CLI/CLI.hpp>

#include <sys/resource.h>

#include <cstdio>
#include <sstream>

using namespace polyc::flare;
using namespace polyc::flare::tool;

namespace {
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
} // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_flare_render: flare render throughput per back end", "bench_flare_render"};
  std::string lens_path, backends = "jit,opencl,reference", field_maps = "cosines";
  std::uint64_t samples = 65536, reference_samples = 4096;
  int width = 1024, height = 1024, degree = 3, threads = 0;
  double dx = 0.05, dy = 0.03;
  app.add_option("lens", lens_path)->required();
  app.add_option("--backends", backends, "comma-separated: jit, interpreted, opencl, reference")->capture_default_str();
  app.add_option("--samples,-n", samples, "rays per ghost (polynomial back ends)")->capture_default_str();
  app.add_option("--reference-samples", reference_samples, "rays per ghost for exact tracing")->capture_default_str();
  app.add_option("--width", width)->capture_default_str();
  app.add_option("--height", height)->capture_default_str();
  app.add_option("--degree,-d", degree)->capture_default_str();
  app.add_option("--threads,-j", threads)->capture_default_str();
  app.add_option("--dx", dx)->capture_default_str();
  app.add_option("--dy", dy)->capture_default_str();
  app.add_option("--field-maps", field_maps, "comma-separated: cosines, equidistant, stereographic, equisolid")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    std::printf("| back end | field map | paths | rays/ghost | setup s | render s | render CPU s | rays | "
                "rays/s | rays/CPU-s |\n|---|---|---|---|---|---|---|---|---|---|\n");
    for (const std::string& name : polyc::frontend::split_list(backends))
      for (const std::string& map : polyc::frontend::split_list(field_maps)) {
        FlareLensOptions o;
        o.degree = degree;
        o.field_map = map;
        o.backend = parse_backend(name);
        o.threads = threads;
        const auto t0 = std::chrono::steady_clock::now();
        auto lens = load_flare_lens(lens_path, o);
        const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        RenderSettings rs;
        rs.film.width = width, rs.film.height = height;
        rs.film.sensor_width_mm = lens->lens().sensor.width;
        rs.iris = lens->iris();
        rs.samples = o.backend == Backend::reference ? reference_samples : samples;
        rs.threads = threads;
        if (o.backend == Backend::opencl) rs.tile = 1u << 16;
        Light light;
        light.dx = dx, light.dy = dy;
        FlareRenderer renderer(*lens->evaluator, rs);
        std::vector<std::size_t> all(lens->evaluator->path_count());
        for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
        const double c0 = cpu_seconds();
        const RenderResult r = renderer.render(all, light);
        const double cpu = cpu_seconds() - c0;
        std::fprintf(stderr, "%s: %s\n", name.c_str(), lens->evaluator->describe().c_str());
        std::printf("| %s | %s | %zu | %llu | %.2f | %.2f | %.2f | %.3g | %.3g | %.3g |\n", name.c_str(), map.c_str(),
                    all.size(), static_cast<unsigned long long>(rs.samples), setup, r.seconds, cpu, double(r.rays),
                    r.rays / r.seconds, r.rays / cpu);
        std::fflush(stdout);
      }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_flare_render: error: %s\n", e.what());
    return 1;
  }
}
