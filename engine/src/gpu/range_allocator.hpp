#pragma once
// RangeAllocator: ranges of one block of memory, by offset. Pure CPU (no Vulkan):
// each block of the GPU memory pool (memory_pool.hpp) keeps one, and
// tests/render/range_allocator_test.cpp tests it alone.
//
// Free ranges are kept sorted by offset and merge with their free neighbours when
// a range is freed, so a block that empties is one free range again. Allocation is
// best fit: the smallest free range that holds the request.
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>

namespace ossa::gpu {

/// What a range holds, for Vulkan's bufferImageGranularity: a linear resource (a buffer)
/// and an optimal-tiling image must not share a page of `granularity` bytes.
enum class RangeKind : std::uint8_t { linear, optimal };

class RangeAllocator {
 public:
  /// A block of `size` bytes, all free; `granularity` (a power of two, 1 = no rule) is the page
  /// that linear and optimal ranges never share.
  RangeAllocator(std::uint64_t size, std::uint64_t granularity);

  /// The offset of `size` bytes (0 counts as 1) aligned to `alignment` (a power of two; 0 counts
  /// as 1), in the smallest free range that holds them with the granularity rule kept;
  /// nullopt when none does (the block is unchanged then).
  std::optional<std::uint64_t> allocate(std::uint64_t size, std::uint64_t alignment, RangeKind kind);
  /// Frees the range that allocate() returned at `offset`, merging it with free neighbours.
  /// False (and nothing changes) for an offset that is not an allocated range.
  bool free(std::uint64_t offset);

  std::uint64_t size() const { return size_; }
  std::uint64_t usedBytes() const { return used_bytes_; }  ///< bytes of allocated ranges (no padding)
  bool empty() const { return used_.empty(); }
  std::size_t allocations() const { return used_.size(); }
  std::size_t freeRanges() const { return free_.size(); }
  std::uint64_t largestFree() const;  ///< bytes of the largest free range

 private:
  struct Used {
    std::uint64_t size = 0;
    RangeKind kind = RangeKind::linear;
  };
  /// Where `size` bytes would start inside the free range [begin, end), or nullopt.
  std::optional<std::uint64_t> place(std::uint64_t begin, std::uint64_t end, std::uint64_t size,
                                     std::uint64_t alignment, RangeKind kind) const;
  bool samePage(std::uint64_t a, std::uint64_t b) const { return (a & ~(granularity_ - 1)) == (b & ~(granularity_ - 1)); }

  std::uint64_t size_ = 0;
  std::uint64_t granularity_ = 1;
  std::uint64_t used_bytes_ = 0;
  std::map<std::uint64_t, std::uint64_t> free_;  ///< offset -> size; never two adjacent
  std::map<std::uint64_t, Used> used_;           ///< offset -> allocated range
};

}  // namespace ossa::gpu
