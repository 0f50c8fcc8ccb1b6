// Zeroed memory in its own anonymous mapping, on transparent huge pages where the kernel offers
// them (Linux madvise mode, the Debian default). For the coverage film: fresh pages need no
// memset, and its rows (62 KB apart at 1920 pixels) sit on a few 2 MB pages instead of a new
// 4 KB page per row an edge walks down. docs/BENCHMARKS.md, "Film layout, cloned row step,
// per-band lists" (a few per cent).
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
