#include "ossa/core/large_pages.hpp"

#include <sys/mman.h>

#include <array>
#include <cstdint>
#include <mutex>

namespace ossa {

namespace {

constexpr std::size_t kHugePage = std::size_t(2) << 20;
constexpr std::size_t kPage = 4096;

struct Block {
  void* base = nullptr;
  std::size_t length = 0;
};

/// The live blocks. A fixed table, so that the allocator behind operator new never
/// calls operator new itself; constant-initialised, so usable before main().
struct Table {
  std::mutex mutex;
  std::array<Block, 256> blocks{};
  std::size_t live = 0;
};

Table& table() {
  static constinit Table t;
  return t;
}

/// Maps `length` bytes at a 2 MiB boundary: over-map by one huge page, then trim.
void* mapAligned(std::size_t length) {
  void* raw = mmap(nullptr, length + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) return nullptr;
  auto* base = static_cast<char*>(raw);
  const std::size_t skew = (kHugePage - reinterpret_cast<std::uintptr_t>(base) % kHugePage) % kHugePage;
  if (skew) munmap(base, skew);
  munmap(base + skew + length, kHugePage - skew);
  madvise(base + skew, length, MADV_HUGEPAGE);  // advice only
  return base + skew;
}

}  // namespace

void* allocateLargePages(std::size_t bytes) noexcept {
  if (bytes == 0 || bytes > (std::size_t(1) << 46)) return nullptr;  // nothing, or more than any machine maps
  const std::size_t length = (bytes + kPage - 1) / kPage * kPage;
  Table& t = table();
  std::lock_guard lock(t.mutex);
  if (t.live == t.blocks.size()) return nullptr;
  void* p = mapAligned(length);
  if (!p) return nullptr;
  for (Block& b : t.blocks) {
    if (b.base) continue;
    b = {p, length};
    ++t.live;
    return p;
  }
  munmap(p, length);  // unreachable: live < size means a free slot
  return nullptr;
}

bool freeLargePages(void* p) noexcept {
  // Every block starts on a 2 MiB boundary; malloc's pointers almost never do, so
  // most calls return here without the lock.
  if (!p || reinterpret_cast<std::uintptr_t>(p) % kHugePage != 0) return false;
  Table& t = table();
  std::lock_guard lock(t.mutex);
  for (Block& b : t.blocks) {
    if (b.base != p) continue;
    munmap(b.base, b.length);
    b = {};
    --t.live;
    return true;
  }
  return false;
}

std::size_t liveLargePageBlocks() noexcept {
  Table& t = table();
  std::lock_guard lock(t.mutex);
  return t.live;
}

}  // namespace ossa
