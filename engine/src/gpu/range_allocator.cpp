// RangeAllocator: best-fit ranges of a block with alignment, granularity and merging frees.
#include "gpu/range_allocator.hpp"

#include <algorithm>
#include <iterator>

namespace ossa::gpu {
namespace {

std::uint64_t alignUp(std::uint64_t v, std::uint64_t alignment) { return (v + alignment - 1) & ~(alignment - 1); }

}  // namespace

RangeAllocator::RangeAllocator(std::uint64_t size, std::uint64_t granularity)
    : size_(size), granularity_(std::max<std::uint64_t>(granularity, 1)) {
  if (size_ > 0) free_.emplace(0, size_);
}

std::optional<std::uint64_t> RangeAllocator::place(std::uint64_t begin, std::uint64_t end, std::uint64_t size,
                                                   std::uint64_t alignment, RangeKind kind) const {
  std::uint64_t start = alignUp(begin, alignment);
  // The ranges either side of a free range are allocated ones (free ranges never touch).
  const auto next = used_.lower_bound(end);
  if (next != used_.begin()) {
    const auto prev = std::prev(next);
    if (prev->second.kind != kind && samePage(prev->first + prev->second.size - 1, start))
      start = alignUp(start, std::max(alignment, granularity_));
  }
  if (start < begin || start > end || end - start < size) return std::nullopt;
  if (next != used_.end() && next->second.kind != kind && samePage(start + size - 1, next->first)) return std::nullopt;
  return start;
}

std::optional<std::uint64_t> RangeAllocator::allocate(std::uint64_t size, std::uint64_t alignment, RangeKind kind) {
  size = std::max<std::uint64_t>(size, 1);
  alignment = std::max<std::uint64_t>(alignment, 1);
  auto best = free_.end();
  std::uint64_t best_start = 0;
  for (auto it = free_.begin(); it != free_.end(); ++it) {
    if (it->second < size || (best != free_.end() && it->second >= best->second)) continue;
    if (auto start = place(it->first, it->first + it->second, size, alignment, kind)) {
      best = it;
      best_start = *start;
    }
  }
  if (best == free_.end()) return std::nullopt;
  const std::uint64_t begin = best->first, end = best->first + best->second;
  free_.erase(best);
  if (best_start > begin) free_.emplace(begin, best_start - begin);  // the alignment padding stays free
  if (best_start + size < end) free_.emplace(best_start + size, end - best_start - size);
  used_.emplace(best_start, Used{size, kind});
  used_bytes_ += size;
  return best_start;
}

bool RangeAllocator::free(std::uint64_t offset) {
  const auto u = used_.find(offset);
  if (u == used_.end()) return false;
  std::uint64_t begin = offset, end = offset + u->second.size;
  used_bytes_ -= u->second.size;
  used_.erase(u);
  auto next = free_.lower_bound(begin);
  if (next != free_.end() && next->first == end) {
    end += next->second;
    next = free_.erase(next);
  }
  if (next != free_.begin()) {
    const auto prev = std::prev(next);
    if (prev->first + prev->second == begin) {
      begin = prev->first;
      free_.erase(prev);
    }
  }
  free_.emplace(begin, end - begin);
  return true;
}

std::uint64_t RangeAllocator::largestFree() const {
  std::uint64_t largest = 0;
  for (const auto& [offset, size] : free_) largest = std::max(largest, size);
  return largest;
}

}  // namespace ossa::gpu
