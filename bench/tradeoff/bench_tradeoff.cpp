// The speed/accuracy trade, measured: for each lens, its image path and a sample of ghosts, at
// degrees 1..9 — error against the exact tracer over the plausible domain (rays that pass every
// semi-aperture), split by pupil and field radius, and the cost: terms, FLOPs per ray, ns per ray
// per core of the JIT (float and double), compile time. Writes one CSV row per (lens, path,
// degree); bench/tradeoff/plot_tradeoff.py turns it into docs/tradeoff.md's table and plot.
#include "compiler/codegen/codegen.h"
#include "compiler/passes/degree_select.h"
#include "compiler/passes/prune.h"
#include "compiler/paths/expand.h"
#include "frontend/load.h"
#include "frontend/text_util.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

using namespace polyc;

namespace {

struct Sample {
  std::vector<double> physical;
  std::vector<double> exact;       // x, y, dx, dy at the sensor
  double pupil_r = 0, field_r = 0; // normalized radii of the ray's position and direction
};

// Exactly traced rays that pass every semi-aperture (neither vignetted nor lost).
std::vector<Sample> plausible_rays(const paths::LightPath& path, const paths::ExpansionSetup& setup, int count) {
  std::vector<Sample> out;
  const auto& L = setup.layout;
  for (auto& p : passes::sample_rays(setup, count, 1.0)) {
    auto exact = paths::exact_outputs(path, setup, p.data());
    if (!exact.status.ok() || !exact.status.vignetted.ok()) continue;
    Sample s;
    s.exact.assign(exact.values.begin(), exact.values.begin() + 4);
    auto u = [&](int v) { return (p[v] - setup.inputs[v].offset) / setup.inputs[v].scale; };
    s.pupil_r = std::hypot(u(L.x), u(L.y));
    s.field_r = std::hypot(u(L.dx), u(L.dy));
    s.physical = std::move(p);
    out.push_back(std::move(s));
  }
  return out;
}

double ns_per_ray(const runtime::Module& module, const polyc_path& path, const std::vector<Sample>& rays, bool f64) {
  const std::size_t n = 1 << 14, V = path.num_inputs, O = path.num_outputs;
  std::vector<std::vector<double>> in64(V, std::vector<double>(n)), out64(O, std::vector<double>(n));
  std::vector<std::vector<float>> in32(V, std::vector<float>(n)), out32(O, std::vector<float>(n));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t v = 0; v < V; ++v) {
      in64[v][i] = rays[i % rays.size()].physical[v];
      in32[v][i] = float(in64[v][i]);
    }
  std::vector<const double*> i64;
  std::vector<double*> o64;
  std::vector<const float*> i32;
  std::vector<float*> o32;
  for (auto& v : in64) i64.push_back(v.data());
  for (auto& v : out64) o64.push_back(v.data());
  for (auto& v : in32) i32.push_back(v.data());
  for (auto& v : out32) o32.push_back(v.data());
  auto run = [&] {
    if (f64) module.eval(path, i64.data(), o64.data(), n);
    else module.eval(path, i32.data(), o32.data(), n);
  };
  run();
  using clock = std::chrono::steady_clock;
  int reps = 0;
  const auto start = clock::now();
  double elapsed = 0;
  do {
    run();
    ++reps;
    elapsed = std::chrono::duration<double>(clock::now() - start).count();
  } while (elapsed < 0.1);
  return elapsed / (double(reps) * n) * 1e9;
}

struct Errors {
  double max_um = 0, rms_um = 0, max_dir = 0, rms_dir = 0;
  double max_um_centre = 0, max_um_rim_pupil = 0, max_um_rim_field = 0; // split by radius
};

Errors measure(const poly::PolySystem& system, const std::vector<Sample>& rays) {
  Errors e;
  std::vector<double> out(system.outputs.size());
  double sum_p = 0, sum_d = 0;
  for (const Sample& s : rays) {
    poly::evaluate(system, s.physical.data(), out.data());
    const double p = std::hypot(out[0] - s.exact[0], out[1] - s.exact[1]) * 1e3;
    const double d = std::hypot(out[2] - s.exact[2], out[3] - s.exact[3]);
    e.max_um = std::max(e.max_um, p);
    e.max_dir = std::max(e.max_dir, d);
    sum_p += p * p;
    sum_d += d * d;
    if (s.pupil_r <= 0.5 && s.field_r <= 0.5) e.max_um_centre = std::max(e.max_um_centre, p);
    if (s.pupil_r > 0.5) e.max_um_rim_pupil = std::max(e.max_um_rim_pupil, p);
    if (s.field_r > 0.5) e.max_um_rim_field = std::max(e.max_um_rim_field, p);
  }
  e.rms_um = std::sqrt(sum_p / rays.size());
  e.rms_dir = std::sqrt(sum_d / rays.size());
  return e;
}

} // namespace

int main(int argc, char** argv) {
  std::string lenses = "brendel-tessar,canon-zoom,itoh-zoom,canon-anamorphic-42";
  int max_degree = 9, ghosts = 2, count = 2000;
  double prune_mm = 1e-3; // the pruned variant: dropped terms change positions by at most this
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--lenses")) lenses = argv[i + 1];
    else if (!std::strcmp(argv[i], "--max-degree")) max_degree = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--ghosts")) ghosts = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--rays")) count = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--prune")) prune_mm = std::atof(argv[i + 1]);
  }
  std::printf("lens,path,degree,terms,flops_per_ray,ns_per_ray_f32,ns_per_ray_f64,compile_s,rays,"
              "max_um,rms_um,max_dir,rms_dir,max_um_centre,max_um_rim_pupil,max_um_rim_field\n");
  for (const std::string& name : frontend::split_list(lenses)) {
    LensFile file = frontend::load_lens(std::string(POLYC_SOURCE_DIR) + "/lenses/" + name + ".lens");
    Scene scene = file.scene;
    scene.out_sensor_direction = true;
    scene.out_stop_passes = false;
    scene.out_transmittance = false;
    paths::ExpansionSetup base = paths::make_setup(file.lens, scene, 1);
    auto all = paths::enumerate_paths(file.lens, scene, base.path_options);
    // The image path and `ghosts` ghosts spread evenly over the enumeration order.
    std::vector<const paths::LightPath*> chosen{&all.front()};
    for (int g = 1; g <= ghosts && all.size() > 1; ++g) chosen.push_back(&all[1 + (all.size() - 2) * g / (ghosts + 1)]);
    for (const paths::LightPath* path : chosen) {
      const auto rays = plausible_rays(*path, base, count);
      if (rays.size() < 50) {
        std::fprintf(stderr, "%s %s: only %zu plausible rays, skipped\n", name.c_str(), path->path.name.c_str(),
                     rays.size());
        continue;
      }
      for (int d = 1; d <= max_degree; d += 2) { // symmetric paths: even degrees add no terms
        paths::ExpansionSetup setup = paths::make_setup(file.lens, scene, d);
        poly::PolySystem full = paths::expand_path(*path, setup);
        for (int variant = 0; variant < 2; ++variant) {
          poly::PolySystem system = full;
          if (variant == 1) {
            passes::prune_terms(system, prune_mm);
            system.name += "+prune";
            if (system.total_terms() == full.total_terms()) continue; // nothing to drop
          }
          const Errors e = measure(system, rays);
          codegen::Options options;
          options.threads = 1;
          options.precision = codegen::Precision::f32;
          codegen::CompileReport report;
          auto m32 = codegen::compile_jit({&system, 1}, options, &report);
          options.precision = codegen::Precision::f64;
          auto m64 = codegen::compile_jit({&system, 1}, options);
          const polyc_path& p32 = m32.path(system.name);
          const double f32 = ns_per_ray(m32, p32, rays, false);
          const double f64 = ns_per_ray(m64, m64.path(system.name), rays, true);
          std::printf("%s,%s,%d,%d,%u,%.2f,%.2f,%.4f,%zu,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g\n", name.c_str(),
                      system.name.c_str(), d, system.total_terms(), p32.flops_per_ray, f32, f64, report.times.total,
                      rays.size(), e.max_um, e.rms_um, e.max_dir, e.rms_dir, e.max_um_centre, e.max_um_rim_pupil,
                      e.max_um_rim_field);
          std::fflush(stdout);
        }
      }
    }
  }
  return 0;
}
