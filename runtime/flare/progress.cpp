// Progress bar drawing with carriage returns; elapsed time and a linear ETA.
#include "runtime/flare/progress.h"

#include <cstdio>
#include <unistd.h>

namespace polyc::flare {

ProgressBar::ProgressBar(std::string label, std::uint64_t total, Mode mode)
    : label_(std::move(label)), total_(total ? total : 1),
      enabled_(mode == Mode::Always || (mode == Mode::Auto && isatty(STDERR_FILENO))),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

void ProgressBar::update(std::uint64_t done) {
  if (!enabled_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  draw(done);
}

void ProgressBar::finish() {
  if (!enabled_ || finished_) return;
  draw(total_);
  std::fputc('\n', stderr);
  finished_ = true;
}

void ProgressBar::draw(std::uint64_t done) {
  constexpr int kWidth = 30;
  const double f = done >= total_ ? 1.0 : double(done) / double(total_);
  const int filled = static_cast<int>(f * kWidth);
  char bar[kWidth + 1];
  for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '.';
  bar[kWidth] = 0;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta = f > 0 ? elapsed * (1.0 - f) / f : 0.0;
  std::fprintf(stderr, "\r%s [%s] %3.0f%% %6.1fs  eta %5.1fs", label_.c_str(), bar, 100.0 * f, elapsed, eta);
  std::fflush(stderr);
}

} // namespace polyc::flare
