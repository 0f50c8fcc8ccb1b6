// A zeroed array of doubles in its own anonymous mapping, on transparent huge pages where the
// kernel offers them (Linux madvise mode, the Debian default). The coverage film's rows are
// 46 KB apart at 1920 pixels, so an edge walking down a column touches a new 4 KB page every row;
// on 2 MB pages a 4 MB sub-band of film takes two TLB entries instead of a thousand.
// docs/BENCHMARKS.md, "Huge pages for the film".
#pragma once
#include <cstddef>

namespace polyc::flare {

class PageBuffer {
public:
  PageBuffer() = default;
  explicit PageBuffer(std::size_t count); // count doubles, all 0; throws std::bad_alloc
  PageBuffer(PageBuffer&& o) noexcept : data_(o.data_), count_(o.count_), bytes_(o.bytes_), base_(o.base_) {
    o.data_ = nullptr, o.count_ = o.bytes_ = 0, o.base_ = nullptr;
  }
  PageBuffer& operator=(PageBuffer&& o) noexcept;
  PageBuffer(const PageBuffer&) = delete;
  PageBuffer& operator=(const PageBuffer&) = delete;
  ~PageBuffer();

  double* data() { return data_; }
  const double* data() const { return data_; }
  std::size_t size() const { return count_; }
  double& operator[](std::size_t i) { return data_[i]; }
  const double& operator[](std::size_t i) const { return data_[i]; }

private:
  void release();
  double* data_ = nullptr;
  std::size_t count_ = 0, bytes_ = 0; // bytes_: the whole mapping
  void* base_ = nullptr;              // the mapping (data_ is its first 2 MB boundary)
};

} // namespace polyc::flare
