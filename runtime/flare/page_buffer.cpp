#include "runtime/flare/page_buffer.h"

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace polyc::flare {
namespace {
constexpr std::size_t kHugePage = std::size_t(2) << 20;
} // namespace

PageBuffer::PageBuffer(std::size_t want) {
  if (want == 0) return;
#if defined(__linux__)
  // One huge page more than needed, so that the data can start on a 2 MB boundary (only whole,
  // aligned 2 MB ranges are backed by huge pages). Fresh anonymous pages read as zero.
  bytes_ = want + kHugePage;
  void* p = mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
  base_ = p;
  const std::uintptr_t a = (reinterpret_cast<std::uintptr_t>(p) + kHugePage - 1) & ~(kHugePage - 1);
  data_ = reinterpret_cast<void*>(a);
  if (want >= kHugePage) madvise(data_, want, MADV_HUGEPAGE); // advice only: failure leaves 4 KB pages
#else
  bytes_ = (want + 63) / 64 * 64;
  base_ = std::aligned_alloc(64, bytes_);
  if (!base_) throw std::bad_alloc();
  std::memset(base_, 0, bytes_);
  data_ = base_;
#endif
}

PageBuffer& PageBuffer::operator=(PageBuffer&& o) noexcept {
  if (this != &o) {
    release();
    data_ = o.data_, bytes_ = o.bytes_, base_ = o.base_;
    o.data_ = nullptr, o.bytes_ = 0, o.base_ = nullptr;
  }
  return *this;
}

PageBuffer::~PageBuffer() { release(); }

void PageBuffer::release() {
  if (!base_) return;
#if defined(__linux__)
  munmap(base_, bytes_);
#else
  std::free(base_);
#endif
  base_ = nullptr, data_ = nullptr;
}

} // namespace polyc::flare
