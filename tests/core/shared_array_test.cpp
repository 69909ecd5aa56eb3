// SharedArray: copies share one buffer; a write to a shared one copies it first.
#include <gtest/gtest.h>

#include "ossa/core/shared_array.hpp"

namespace ossa {
namespace {

TEST(SharedArray, CopiesShareOneBufferUntilOneIsWritten) {
  SharedArray<float> a = std::vector<float>{1, 2, 3};
  const SharedArray<float> b = a;
  EXPECT_TRUE(a.sameBuffer(b));
  EXPECT_EQ(a.data(), b.data());
  a.push_back(4);  // shared: copied first, b keeps its values
  EXPECT_FALSE(a.sameBuffer(b));
  EXPECT_EQ(a, (std::vector<float>{1, 2, 3, 4}));
  EXPECT_EQ(b, (std::vector<float>{1, 2, 3}));
  const float* before = a.data();
  a.edit()[0] = 9;  // no other owner now: written in place
  EXPECT_EQ(a.data(), before);
  EXPECT_EQ(a[0], 9.0f);
  EXPECT_EQ(b[0], 1.0f);
}

TEST(SharedArray, EmptyArraysShareNothing) {
  SharedArray<int> a, b;
  EXPECT_TRUE(a.empty());
  EXPECT_EQ(a.size(), 0u);
  EXPECT_FALSE(a.sameBuffer(b));
  EXPECT_EQ(a.buffer(), nullptr);
  EXPECT_TRUE(a.vector().empty());
  const SharedArray<int> none = std::vector<int>{};
  EXPECT_EQ(none.buffer(), nullptr);
  a.insert(a.end(), none.begin(), none.end());
  EXPECT_TRUE(a.empty());
  a.assign(3, 7);
  const SharedArray<int> c = a;
  a.clear();
  EXPECT_TRUE(a.empty());
  EXPECT_EQ(c, (std::vector<int>{7, 7, 7}));
}

}  // namespace
}  // namespace ossa
