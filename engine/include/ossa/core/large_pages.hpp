#pragma once
// Large blocks in transparent huge pages, for a program's allocator to use.
#include <cstddef>

namespace ossa {

/// Blocks this size or larger are worth a mapping of their own (one 2 MiB huge page
/// holds as much as 512 ordinary pages, and each page costs a fault when first touched).
inline constexpr std::size_t kLargePageBlock = std::size_t(2) << 20;

/// A fresh anonymous mapping of at least `bytes` bytes, aligned to 2 MiB and advised
/// for transparent huge pages (madvise; without THP it is ordinary pages). The kernel
/// zero-fills it, one huge page at a time as it is touched. Returns nullptr when the
/// mapping fails or when 256 blocks are alive already: the caller then uses malloc.
/// Thread-safe; it never allocates on the heap.
void* allocateLargePages(std::size_t bytes) noexcept;

/// Unmaps `p` when allocateLargePages returned it, and returns true; returns false for
/// any other pointer (which the caller frees as it was allocated). Thread-safe.
bool freeLargePages(void* p) noexcept;

/// Blocks allocateLargePages handed out that are not freed yet.
std::size_t liveLargePageBlocks() noexcept;

}  // namespace ossa
