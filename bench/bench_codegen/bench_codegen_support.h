// Shared helpers of the codegen benchmarks: CPU/wall clocks, best-of timing, compiling C source
// with a system compiler (the "source path"), and the measured FMA peak of this core.
#pragma once
#include <sys/resource.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>

namespace polyc::bench {

inline double wall_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
inline double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}
inline double children_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return u.ru_utime.tv_sec + u.ru_utime.tv_usec * 1e-6 + u.ru_stime.tv_sec + u.ru_stime.tv_usec * 1e-6;
}

// Best (smallest) CPU time of `reps` runs of f.
template <class F> double best_cpu(int reps, F&& f) {
  double best = 1e300;
  for (int r = 0; r < reps; ++r) {
    double t0 = thread_cpu_s();
    f();
    best = std::min(best, thread_cpu_s() - t0);
  }
  return best;
}

struct SourceCompile {
  bool ok = false;
  double cpu_s = 0, wall_s = 0;
  std::string so;
};

// Compile C text to a shared object with `compiler flags`; times the child process.
inline SourceCompile compile_c(const std::string& source, const std::string& compiler, const std::string& flags,
                               const std::string& stem) {
  SourceCompile r;
  auto dir = std::filesystem::temp_directory_path() / "polyc-bench";
  std::filesystem::create_directories(dir);
  std::string c = (dir / (stem + ".c")).string();
  r.so = (dir / (stem + ".so")).string();
  std::ofstream(c) << source;
  std::string cmd = compiler + " " + flags + " -shared -fPIC -o " + r.so + " " + c + " 2>/dev/null";
  double c0 = children_cpu_s(), w0 = wall_s();
  int rc = std::system(cmd.c_str());
  r.cpu_s = children_cpu_s() - c0;
  r.wall_s = wall_s() - w0;
  r.ok = rc == 0;
  return r;
}

inline bool have_program(const std::string& name) {
  return std::system(("command -v " + name + " >/dev/null 2>&1").c_str()) == 0;
}

// FMA instructions per nanosecond on one core, 256-bit (ymm) and 512-bit (zmm) operands:
// 12 independent chains, enough to cover latency x pipes; the best of `reps` runs of 12 x
// `iterations` multiply-adds (zmm: 0 where the host has no AVX-512F).
double fma_per_ns_ymm(long iterations = 20'000'000, int reps = 3);
double fma_per_ns_zmm(long iterations = 20'000'000, int reps = 3);

} // namespace polyc::bench
