// A fixed set of worker threads that run index-parallel loops: the renderer's only parallelism.
// Results never depend on which worker ran an item, so this adds no nondeterminism.
#pragma once
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace polyc::flare {

// CPU time of the whole process (every thread) so far, seconds: the stage timers of a render.
double process_cpu_seconds();

class WorkerPool {
public:
  // threads <= 0: one per hardware thread. The calling thread works too.
  explicit WorkerPool(int threads = 0);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }
  // Calls fn(item, worker) for every item in [0, count), worker in [0, size()); returns when
  // all are done and rethrows the first exception an item threw.
  void run(std::size_t count, const std::function<void(std::size_t, int)>& fn);

private:
  void work(int worker);
  void drain(int worker);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(std::size_t, int)>* job_ = nullptr;
  std::size_t count_ = 0, next_ = 0;
  int busy_ = 0;
  unsigned long generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

} // namespace polyc::flare
