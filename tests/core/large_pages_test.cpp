// allocateLargePages / freeLargePages: the blocks behind the ossa program's
// operator new for large allocations (app/large_block_new.cpp).
#include "ossa/core/large_pages.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace ossa {
namespace {

constexpr std::size_t kHuge = std::size_t(2) << 20;

/// The VmFlags line of the mapping that holds `p` in /proc/self/smaps ("" if none).
std::string vmFlagsOf(const void* p) {
  std::ifstream smaps("/proc/self/smaps");
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  bool inside = false;
  for (std::string line; std::getline(smaps, line);) {
    std::uintptr_t lo = 0, hi = 0;
    char dash = 0;
    if (std::sscanf(line.c_str(), "%lx%c%lx", &lo, &dash, &hi) == 3 && dash == '-') inside = at >= lo && at < hi;
    else if (inside && line.rfind("VmFlags:", 0) == 0) return line;
  }
  return "";
}

TEST(LargePages, ABlockIsAlignedWritableAndFreedByItsOwner) {
  const std::size_t live = liveLargePageBlocks();
  constexpr std::size_t kBytes = 3 * kHuge + 123;
  auto* p = static_cast<unsigned char*>(allocateLargePages(kBytes));
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p) % kHuge, 0u);
  EXPECT_EQ(liveLargePageBlocks(), live + 1);
  EXPECT_EQ(p[0], 0u);  // a fresh mapping reads as zeros
  EXPECT_EQ(p[kBytes - 1], 0u);
  std::memset(p, 0xab, kBytes);
  EXPECT_EQ(p[kBytes - 1], 0xabu);
  // Advised for huge pages, where the kernel has transparent huge pages at all.
  if (std::filesystem::exists("/sys/kernel/mm/transparent_hugepage/enabled")) {
    EXPECT_NE(vmFlagsOf(p).find(" hg"), std::string::npos) << vmFlagsOf(p);
  }
  EXPECT_TRUE(freeLargePages(p));
  EXPECT_EQ(liveLargePageBlocks(), live);
  EXPECT_EQ(vmFlagsOf(p), "") << "the block is unmapped";
}

TEST(LargePages, OtherPointersAreNotItsToFree) {
  EXPECT_FALSE(freeLargePages(nullptr));
  void* small = std::malloc(64);
  EXPECT_FALSE(freeLargePages(small));
  std::free(small);
  // A 2 MiB-aligned block that malloc made: aligned like ours, still not ours.
  void* aligned = std::aligned_alloc(kHuge, kHuge);
  ASSERT_NE(aligned, nullptr);
  EXPECT_FALSE(freeLargePages(aligned));
  std::free(aligned);
  void* mine = allocateLargePages(kHuge);
  ASSERT_NE(mine, nullptr);
  EXPECT_TRUE(freeLargePages(mine));
  EXPECT_FALSE(freeLargePages(mine)) << "freed twice";
}

TEST(LargePages, AFullTableAndAbsurdSizesFallBackToTheCaller) {
  EXPECT_EQ(allocateLargePages(0), nullptr);
  EXPECT_EQ(allocateLargePages(SIZE_MAX), nullptr);
  EXPECT_EQ(allocateLargePages(SIZE_MAX - kHuge), nullptr);
  std::vector<void*> blocks;
  while (void* p = allocateLargePages(kHuge)) {  // untouched: costs address space only
    blocks.push_back(p);
    ASSERT_LE(blocks.size(), 256u);
  }
  EXPECT_EQ(liveLargePageBlocks(), 256u);
  for (void* p : blocks) EXPECT_TRUE(freeLargePages(p));
  EXPECT_EQ(liveLargePageBlocks(), 0u);
}

TEST(LargePages, TwoThreadsAllocateAndFreeAtOnce) {
  auto churn = [](int seed) {
    for (int i = 0; i < 200; ++i) {
      const std::size_t bytes = kHuge + std::size_t((i * 7919 + seed) % 4096) * 512;
      auto* p = static_cast<unsigned char*>(allocateLargePages(bytes));
      if (!p) continue;
      p[bytes - 1] = static_cast<unsigned char>(i);
      if (!freeLargePages(p)) std::abort();
    }
  };
  std::thread a(churn, 1), b(churn, 2);
  a.join();
  b.join();
  EXPECT_EQ(liveLargePageBlocks(), 0u);
}

}  // namespace
}  // namespace ossa
