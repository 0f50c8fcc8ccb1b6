// Zeroed memory in its own anonymous mapping, on transparent huge pages where the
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
  explicit PageBuffer(std::size_t bytes); // all 0, aligned to 64 bytes at least; throws std::bad_alloc
  PageBuffer(PageBuffer&& o) noexcept : data_(o.data_), bytes_(o.bytes_), base_(o.base_) {
    o.data_ = nullptr, o.bytes_ = 0, o.base_ = nullptr;
  }
  PageBuffer& operator=(PageBuffer&& o) noexcept;
  PageBuffer(const PageBuffer&) = delete;
  PageBuffer& operator=(const PageBuffer&) = delete;
  ~PageBuffer();

  void* data() { return data_; }
  const void* data() const { return data_; }

private:
  void release();
  void* data_ = nullptr;
  std::size_t bytes_ = 0; // the whole mapping
  void* base_ = nullptr;  // the mapping (data_ is its first 2 MB boundary)
};

} // namespace polyc::flare
