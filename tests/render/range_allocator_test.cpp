// RangeAllocator (engine/src/gpu/range_allocator.hpp), the GPU memory pool's
// allocator inside one block, tested alone: no Vulkan.
#include <gtest/gtest.h>

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "gpu/range_allocator.hpp"

namespace ossa::gpu {
namespace {

constexpr std::uint64_t kBlock = 1 << 20;

/// The block's ranges never overlap: checks a set of [offset, offset + size).
struct Range {
  std::uint64_t offset, size;
  RangeKind kind;
};
bool overlap(const Range& a, const Range& b) { return a.offset < b.offset + b.size && b.offset < a.offset + a.size; }

TEST(RangeAllocator, OffsetsKeepTheirAlignment) {
  RangeAllocator a(kBlock, 1);
  ASSERT_TRUE(a.allocate(3, 1, RangeKind::linear));  // leaves the next free byte at 3
  for (std::uint64_t align : {4u, 16u, 256u, 4096u}) {
    auto off = a.allocate(10, align, RangeKind::linear);
    ASSERT_TRUE(off) << align;
    EXPECT_EQ(*off % align, 0u) << align;
  }
}

TEST(RangeAllocator, LinearAndOptimalRangesNeverShareAGranularityPage) {
  constexpr std::uint64_t kPage = 1024;
  RangeAllocator a(kBlock, kPage);
  auto buffer = a.allocate(100, 16, RangeKind::linear);
  auto image = a.allocate(100, 16, RangeKind::optimal);
  ASSERT_TRUE(buffer && image);
  EXPECT_EQ(*image, kPage) << "the image starts on a page of its own";
  auto buffer2 = a.allocate(100, 16, RangeKind::linear);
  ASSERT_TRUE(buffer2);
  EXPECT_EQ(*buffer2, *buffer + 112) << "a buffer beside a buffer needs only its alignment, before the image's page";
  auto big = a.allocate(900, 16, RangeKind::linear);  // no room before the image's page: after it
  ASSERT_TRUE(big);
  EXPECT_EQ(*big, 2 * kPage) << "a buffer after the image starts past the image's last page";
  auto image2 = a.allocate(50, 16, RangeKind::optimal);
  ASSERT_TRUE(image2);
  EXPECT_EQ(*image2, *image + 112) << "an image beside an image needs only its alignment";
}

TEST(RangeAllocator, AFreedRangeIsReused) {
  RangeAllocator a(kBlock, 1);
  auto first = a.allocate(4096, 256, RangeKind::linear);
  auto second = a.allocate(4096, 256, RangeKind::linear);
  ASSERT_TRUE(first && second);
  EXPECT_TRUE(a.free(*first));
  auto again = a.allocate(4000, 256, RangeKind::linear);
  ASSERT_TRUE(again);
  EXPECT_EQ(*again, *first) << "best fit: the freed hole, not the big tail";
  EXPECT_FALSE(a.free(*first + 1)) << "an offset that is no range";
}

TEST(RangeAllocator, FreesMergeWithTheirNeighboursBackToOneRange) {
  RangeAllocator a(kBlock, 1);
  std::vector<std::uint64_t> offs;
  for (int i = 0; i < 8; ++i) offs.push_back(*a.allocate(1000 + 37 * i, 1, RangeKind::linear));
  for (int i : {1, 3, 5}) ASSERT_TRUE(a.free(offs[i]));
  EXPECT_EQ(a.freeRanges(), 4u) << "three holes and the tail";
  for (int i : {0, 2, 4, 6, 7}) ASSERT_TRUE(a.free(offs[i]));
  EXPECT_TRUE(a.empty());
  EXPECT_EQ(a.freeRanges(), 1u);
  EXPECT_EQ(a.largestFree(), kBlock);
  EXPECT_TRUE(a.allocate(kBlock, 1, RangeKind::optimal)) << "the whole block again";
}

TEST(RangeAllocator, AFullBlockSaysSoAndStaysUnchanged) {
  RangeAllocator a(4096, 1);
  ASSERT_TRUE(a.allocate(3000, 1, RangeKind::linear));
  EXPECT_FALSE(a.allocate(2000, 1, RangeKind::linear)) << "the pool takes a new block then";
  EXPECT_EQ(a.usedBytes(), 3000u);
  EXPECT_EQ(a.allocations(), 1u);
  EXPECT_TRUE(a.allocate(1096, 1, RangeKind::linear)) << "what is left still serves";
  EXPECT_FALSE(a.allocate(1, 1, RangeKind::linear));
}

TEST(RangeAllocator, FragmentationLeavesNoRoomForALargeRangeUntilTheHolesMerge) {
  RangeAllocator a(64 * 1024, 1);
  std::vector<std::uint64_t> offs;
  for (int i = 0; i < 64; ++i) offs.push_back(*a.allocate(1024, 1, RangeKind::linear));
  for (int i = 0; i < 64; i += 2) ASSERT_TRUE(a.free(offs[i]));
  EXPECT_EQ(a.usedBytes(), 32u * 1024);
  EXPECT_FALSE(a.allocate(2048, 1, RangeKind::linear)) << "half the block is free, in 1 KiB holes";
  ASSERT_TRUE(a.free(offs[1]));
  auto off = a.allocate(3072, 1, RangeKind::linear);
  ASSERT_TRUE(off) << "holes 0, 1 and 2 merged";
  EXPECT_EQ(*off, offs[0]);
}

TEST(RangeAllocator, RandomAllocationsNeverOverlapAndAllFreeBackToOneRange) {
  constexpr std::uint64_t kPage = 256;
  RangeAllocator a(kBlock, kPage);
  std::mt19937 rng(7);
  std::vector<Range> live;
  for (int step = 0; step < 4000; ++step) {
    if (!live.empty() && (rng() % 3 == 0 || live.size() > 200)) {
      const std::size_t i = rng() % live.size();
      ASSERT_TRUE(a.free(live[i].offset));
      live.erase(live.begin() + static_cast<std::ptrdiff_t>(i));
      continue;
    }
    const Range r{0, 1 + rng() % 8000, rng() % 2 ? RangeKind::linear : RangeKind::optimal};
    const std::uint64_t align = std::uint64_t(1) << (rng() % 9);
    auto off = a.allocate(r.size, align, r.kind);
    if (!off) continue;
    const Range placed{*off, r.size, r.kind};
    ASSERT_EQ(placed.offset % align, 0u);
    ASSERT_LE(placed.offset + placed.size, kBlock);
    for (const Range& o : live) {
      ASSERT_FALSE(overlap(placed, o)) << "step " << step;
      if (o.kind == placed.kind) continue;
      const Range& lo = o.offset < placed.offset ? o : placed;
      const Range& hi = o.offset < placed.offset ? placed : o;
      ASSERT_NE((lo.offset + lo.size - 1) / kPage, hi.offset / kPage) << "step " << step << ": kinds share a page";
    }
    live.push_back(placed);
  }
  for (const Range& r : live) ASSERT_TRUE(a.free(r.offset));
  EXPECT_TRUE(a.empty());
  EXPECT_EQ(a.freeRanges(), 1u);
}

}  // namespace
}  // namespace ossa::gpu
