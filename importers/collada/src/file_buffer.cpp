// FileBuffer: a file's bytes with zero padding; large ones in huge pages.
#include <sys/mman.h>

#include "collada_internal.hpp"

namespace ossa::collada {

namespace {
constexpr std::size_t kHugePage = std::size_t(2) << 20;
}  // namespace

void FileBuffer::allocate(std::size_t size) {
  release();
  const std::size_t total = size + kPadding;
  if (total >= kHugePage) {
    // An anonymous mapping is zero-filled by the kernel; aligned to 2 MiB (over-map,
    // then trim) so that madvise can back it with whole huge pages.
    const std::size_t length = (total + kHugePage - 1) / kHugePage * kHugePage;
    void* raw = mmap(nullptr, length + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw != MAP_FAILED) {
      auto* base = static_cast<char*>(raw);
      const std::size_t skew = (kHugePage - reinterpret_cast<std::uintptr_t>(base) % kHugePage) % kHugePage;
      if (skew) munmap(base, skew);
      if (kHugePage - skew) munmap(base + skew + length, kHugePage - skew);
      bytes_ = base + skew;
      mapped_ = length;
      madvise(bytes_, length, MADV_HUGEPAGE);  // advice only: without THP it stays 4 KiB pages
      size_ = size;
      return;
    }
  }
  bytes_ = new char[total];
  std::memset(bytes_ + size, 0, kPadding);
  size_ = size;
}

void FileBuffer::discard(const char* begin, const char* end) {
  constexpr std::uintptr_t kPage = 4096;
  if (!mapped_ || !holds(begin) || !holds(end) || end <= begin) return;
  const std::uintptr_t first = (reinterpret_cast<std::uintptr_t>(begin) + kPage - 1) & ~(kPage - 1);
  const std::uintptr_t last = reinterpret_cast<std::uintptr_t>(end) & ~(kPage - 1);
  if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_DONTNEED);
}

void FileBuffer::release() {
  if (bytes_ && mapped_) munmap(bytes_, mapped_);
  else delete[] bytes_;
  bytes_ = nullptr;
  size_ = mapped_ = 0;
}

}  // namespace ossa::collada
