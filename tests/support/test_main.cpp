// Shared GoogleTest main: death tests run in a fresh process ("threadsafe");
// the allocator is set up as in the ossa program.
#include <gtest/gtest.h>

#include "ossa/core/memory.hpp"

int main(int argc, char** argv) {
  ossa::keepFrameMemoryInHeap();  // as the ossa program does
  ::testing::InitGoogleTest(&argc, argv);
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  return RUN_ALL_TESTS();
}
