// keepFrameMemoryInHeap: the multi-MiB blocks a frame frees stay in the heap.
#include "ossa/core/memory.hpp"

#include <gtest/gtest.h>

#include <cstdlib>  // defines __GLIBC__ with glibc
#include <cstring>

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)  // ASan replaces glibc's malloc
#include <malloc.h>

namespace ossa {
namespace {

TEST(Memory, FreedFrameBuffersStayInTheHeap) {
  ASSERT_TRUE(keepFrameMemoryInHeap());
  constexpr std::size_t kBlock = std::size_t(16) << 20;  // glibc's default would mmap it
  const struct mallinfo2 before = mallinfo2();
  char* volatile block = static_cast<char*>(std::malloc(kBlock));
  ASSERT_NE(block, nullptr);
  std::memset(block, 1, kBlock);
  const struct mallinfo2 during = mallinfo2();
  EXPECT_LT(during.hblkhd, before.hblkhd + kBlock) << "the block was mmap'd: freeing it would unmap it";
  volatile char sink = block[kBlock - 1];
  (void)sink;
  std::free(block);
  const struct mallinfo2 after = mallinfo2();
  EXPECT_GE(after.fordblks, kBlock) << "the freed block was trimmed back to the kernel";
  // And the next frame's block reuses it: no new memory from the kernel.
  char* volatile again = static_cast<char*>(std::malloc(kBlock));
  ASSERT_NE(again, nullptr);
  EXPECT_LE(mallinfo2().arena, after.arena);
  std::free(again);
}

}  // namespace
}  // namespace ossa
#endif
