// FileBuffer: a file's bytes with zero padding; large ones in huge pages.
#include <sys/mman.h>

#include "collada_internal.hpp"
#include "ossa/core/large_pages.hpp"

namespace ossa::collada {

void FileBuffer::allocate(std::size_t size) {
  release();
  const std::size_t total = size + kPadding;
  // A large buffer in a fresh, zero-filled mapping in huge pages (the same blocks the
  // ossa program's operator new uses), so the padding is zero already.
  if (total >= kLargePageBlock) {
    if (void* p = allocateLargePages(total)) {
      bytes_ = static_cast<char*>(p);
      mapped_ = total;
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
  if (bytes_ && mapped_) freeLargePages(bytes_);
  else delete[] bytes_;
  bytes_ = nullptr;
  size_ = mapped_ = 0;
}

}  // namespace ossa::collada
