// bench_walk: one image path compiled with different walks (and, for experiments, environment
// settings read by the code generator at compile time), timed round robin in one process, so a
// busy host moves every module alike. Prints each module's ns/ray, its ratio to the first, and
// whether its float outputs equal the first's.
//
//   bench_walk DEGREE ROUNDS [--rays N] [--camera LENS] SETTING...
//   SETTING: monomials | horner | auto, then ,KEY=VALUE...; --camera: the lens's camera path
//   (compiler/camera) of that degree instead of the synthetic image path
//   taskset -c 1 build/release/bench/bench_codegen/bench_walk 5 40 monomials horner monomials horner
#include "bench_codegen_support.h"
#include "compiler/camera/camera.h"
#include "compiler/codegen/codegen.h"
#include "frontend/load.h"
#include "synthetic_systems.h"

#include <cstring>
#include <vector>

using namespace polyc;

namespace {


struct Setting {
  std::string text;
  codegen::WalkChoice walk = codegen::WalkChoice::automatic;
  std::vector<std::pair<std::string, std::string>> env;
};

Setting parse(const std::string& text) {
  Setting s;
  s.text = text;
  std::size_t at = 0;
  for (bool first = true; at <= text.size(); first = false) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    at = comma + 1;
    if (first) {
      if (item == "monomials") s.walk = codegen::WalkChoice::monomials;
      else if (item == "horner") s.walk = codegen::WalkChoice::horner;
      else if (item != "auto") throw std::runtime_error("a setting starts with monomials, horner or auto: " + text);
      continue;
    }
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) throw std::runtime_error("expected KEY=VALUE in " + text);
    s.env.emplace_back(item.substr(0, eq), item.substr(eq + 1));
  }
  return s;
}

} // namespace

int main(int argc, char** argv) try {
  if (argc < 4) {
    std::fprintf(stderr,
                 "usage: bench_walk DEGREE ROUNDS SETTING...  (SETTING: monomials|horner|auto[,KEY=VALUE...])\n");
    return 2;
  }
  const int degree = std::atoi(argv[1]), rounds = std::atoi(argv[2]);
  std::size_t kRays = 1024; // per call, as bench_eval
  int first = 3;
  std::string camera_lens;
  for (; first + 1 < argc && argv[first][0] == '-'; first += 2) {
    if (std::strcmp(argv[first], "--rays") == 0) kRays = std::strtoul(argv[first + 1], nullptr, 10);
    else if (std::strcmp(argv[first], "--camera") == 0) camera_lens = argv[first + 1];
    else throw std::runtime_error(std::string("unknown option ") + argv[first]);
  }
  if (kRays < 1 || kRays > (1u << 20)) throw std::runtime_error("--rays is 1 to 1048576");
  if (degree < 1 || degree > 9 || rounds < 1) throw std::runtime_error("DEGREE is 1..9, ROUNDS at least 1");
  std::vector<poly::PolySystem> one{testing::optics_system({6, degree, 9}, 99, "image")};
  if (!camera_lens.empty()) {
    camera::CameraOptions co;
    co.degree = degree;
    one = {camera::build_camera(frontend::load_lens(camera_lens).lens, co).system};
  }
  const std::size_t n_out = one[0].outputs.size();
  std::vector<runtime::Module> modules;
  std::vector<Setting> settings;
  std::vector<std::pair<double, double>> compile_ms; // plan; IR and machine code (CPU ms)
  for (int i = first; i < argc; ++i) {
    settings.push_back(parse(argv[i]));
    for (const auto& [k, v] : settings.back().env) setenv(k.c_str(), v.c_str(), 1);
    codegen::Options o;
    o.walk = settings.back().walk;
    codegen::CompileReport report;
    modules.push_back(codegen::compile_jit(one, o, &report));
    compile_ms.push_back({1e3 * report.times.plan, 1e3 * (report.times.ir_build + report.times.machine_code)});
    for (const auto& [k, v] : settings.back().env) unsetenv(k.c_str());
  }
  auto rays = testing::random_rays(one[0], kRays, 7);
  std::vector<std::vector<float>> in(rays.size(), std::vector<float>(kRays));
  std::vector<const void*> in_ptr;
  for (std::size_t v = 0; v < rays.size(); ++v) {
    for (std::size_t r = 0; r < kRays; ++r) in[v][r] = static_cast<float>(rays[v][r]);
    in_ptr.push_back(in[v].data());
  }
  std::vector<std::vector<std::vector<float>>> out(modules.size(),
                                                   std::vector<std::vector<float>>(n_out, std::vector<float>(kRays)));
  std::vector<std::vector<void*>> out_ptr(modules.size());
  for (std::size_t m = 0; m < modules.size(); ++m)
    for (auto& o : out[m]) out_ptr[m].push_back(o.data());
  std::vector<double> best(modules.size(), 1e300);
  double peak = 0;
  for (int r = 0; r < rounds; ++r) {
    for (std::size_t m = 0; m < modules.size(); ++m) {
      const polyc_path& p = modules[m].paths()[0];
      for (int rep = 0; rep < 3; ++rep) {
        const double t0 = bench::thread_cpu_s();
        for (int call = 0; call < 8; ++call) p.eval(in_ptr.data(), out_ptr[m].data(), kRays, p.table);
        best[m] = std::min(best[m], (bench::thread_cpu_s() - t0) / (8.0 * kRays));
      }
    }
    peak = std::max(peak, bench::fma_per_ns_ymm(250'000, 1));
  }
  std::printf("%s degree %d, %zu rays per call, best of %d rounds x 3 x 8 calls; FMA peak %.2f ymm FMA/ns\n",
              camera_lens.empty() ? "image path" : (camera_lens + ", camera path,").c_str(), degree, kRays, rounds,
              peak);
  for (std::size_t m = 0; m < modules.size(); ++m) {
    std::size_t differ = 0;
    for (std::size_t o = 0; o < n_out; ++o)
      for (std::size_t r = 0; r < kRays; ++r) differ += out[m][o][r] != out[0][o][r];
    const std::string bits = differ ? std::to_string(differ) + " outputs differ from the first" : "same bits";
    std::printf("%-32s %8.2f ns/ray  %.3f of the first  %-34s compile: plan %.1f ms, IR + machine code %.0f ms\n",
                settings[m].text.c_str(), best[m] * 1e9, best[m] / best[0], bits.c_str(), compile_ms[m].first,
                compile_ms[m].second);
  }
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench_walk: %s\n", e.what());
  return 1;
}
