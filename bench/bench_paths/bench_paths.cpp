// Build time of all light paths of a lens: image path + every two-bounce ghost, expanded with
// the shared prefix/suffix scheme, per degree, with wavelength as a variable, on 1 and 2
// threads, through culling (threshold 1e-6) and pruning (1e-4 mm), stage by stage (median of
// several runs); and the direct walk of every path for comparison. Prints a Markdown table.
//   bench_paths [LENS ...]   (default: the 42-line Canon anamorphic and the tessar)
#include "compiler/driver/driver.h"
#include "frontend/load.h"
#include "tests/paths/test_lenses.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

using namespace polyc;

namespace {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// CPU time of the process (all threads): on a shared machine the honest measure of the work.
double cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct Lens {
  std::string name;
  LensSystem lens;
};

// Median of `reps` runs of f (seconds).
template <class F> double median_time(int reps, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    const double t0 = now_s();
    f();
    t.push_back(now_s() - t0);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

} // namespace

int main(int argc, char** argv) {
  std::vector<Lens> lenses;
  try {
    for (int a = 1; a < argc; ++a) lenses.push_back({argv[a], frontend::load_lens(argv[a]).lens});
    if (lenses.empty()) {
      lenses.push_back({"canon-anamorphic-42", frontend::parse_lens_string(test::kAnamorphic42Fx, "a.fx", "fx").lens});
      lenses.push_back({"brendel-tessar", frontend::parse_lens_string(test::kTessarFx, "t.fx", "fx").lens});
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_paths: %s\n", e.what());
    return 1;
  }
  std::printf(
      "| lens | paths | degree | inputs | threads | enumerate ms | prefix ms | suffix chain ms | ghosts ms | "
      "expansion ms | cull ms | prune ms | pipeline ms | pipeline CPU ms | per path µs | terms | direct walks ms |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Lens& l : lenses) {
    for (int degree : {3, 5}) {
      Scene scene;
      scene.degree = degree;
      scene.vary_wavelength = true;
      scene.ghost_threshold = 1e-6;
      scene.tolerance = 1e-4;
      const paths::ExpansionSetup setup = paths::make_setup(l.lens, scene, degree);
      const auto list = paths::enumerate_paths(l.lens, scene, setup.path_options);
      // Every path walked on its own (no sharing, one thread), once: what the sharing saves.
      const double t_direct = now_s();
      for (const auto& p : list) (void)paths::expand_path(p, setup);
      const double direct = now_s() - t_direct;
      const int reps = degree <= 3 ? 7 : 3;
      for (int threads : {1, 2}) {
        driver::Options po;
        po.threads = threads;
        // One pipeline run: its result and the stage hook's times.
        struct Run {
          driver::Compilation c;
          driver::Instrumentation times;
        };
        std::vector<Run> runs;
        std::vector<double> cpu;
        const LensFile file{l.lens, scene, {}};
        for (int r = 0; r < reps; ++r) {
          const double c0 = cpu_s();
          Run run;
          run.c = driver::compile(file, po, &run.times);
          runs.push_back(std::move(run));
          cpu.push_back(cpu_s() - c0);
        }
        std::sort(runs.begin(), runs.end(),
                  [](const Run& a, const Run& b) { return a.times.total() < b.times.total(); });
        std::sort(cpu.begin(), cpu.end());
        const Run& m = runs[runs.size() / 2]; // the median run
        const paths::ExpandTimings& e = m.c.expansion;
        long terms = 0;
        for (const auto& s : m.c.systems) terms += s.total_terms();
        const double total = m.times.total(), enumerate = m.times.seconds("setup") + m.times.seconds("paths");
        std::printf(
            "| %s | %zu | %d | %zu | %d | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.0f | %ld | %.0f |\n",
            l.name.c_str(), list.size(), degree, setup.inputs.size(), threads, 1e3 * enumerate, 1e3 * e.prefix_s,
            1e3 * e.suffix_s, 1e3 * e.ghosts_s, 1e3 * m.times.seconds("expand"), 1e3 * m.times.seconds("cull"),
            1e3 * m.times.seconds("prune"), 1e3 * total, 1e3 * cpu[cpu.size() / 2], 1e6 * total / double(list.size()),
            terms, 1e3 * direct);
        std::fflush(stdout);
      }
    }
  }
  return 0;
}
