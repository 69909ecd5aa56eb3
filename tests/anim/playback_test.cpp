#include "ossa/anim/playback.hpp"

#include <gtest/gtest.h>

namespace ossa::anim {
namespace {

TEST(AdvanceTime, LoopKeepsOvershoot) {
  EXPECT_NEAR(advanceTime(0.9f, 0.2f, 1.0f, true, 0.0f, 1.0f), 0.1f, 1e-6f);
  EXPECT_NEAR(advanceTime(0.5f, 2.3f, 1.0f, true, 0.0f, 1.0f), 0.8f, 1e-5f);  // whole periods skipped
  EXPECT_NEAR(advanceTime(2.5f, 1.0f, 1.0f, true, 1.0f, 3.0f), 1.5f, 1e-6f);  // clip not at 0
  EXPECT_NEAR(advanceTime(0.9f, 0.1f, 2.0f, true, 0.0f, 1.0f), 0.1f, 1e-6f);  // speed scales dt
  EXPECT_FLOAT_EQ(advanceTime(0.5f, 0.5f, 1.0f, true, 0.0f, 1.0f), 0.0f);     // end wraps to start
}

TEST(AdvanceTime, LoopNegativeSpeed) {
  EXPECT_NEAR(advanceTime(0.1f, 0.2f, -1.0f, true, 0.0f, 1.0f), 0.9f, 1e-6f);
  EXPECT_NEAR(advanceTime(1.2f, 0.4f, -1.0f, true, 1.0f, 2.0f), 1.8f, 1e-6f);
  EXPECT_NEAR(advanceTime(0.25f, 3.5f, -1.0f, true, 0.0f, 1.0f), 0.75f, 1e-5f);
  const float t = advanceTime(0.0f, 1e-9f, -1.0f, true, 0.0f, 1.0f);
  EXPECT_GE(t, 0.0f);
  EXPECT_LT(t, 1.0f);
}

TEST(AdvanceTime, ClampWhenNotLooping) {
  EXPECT_FLOAT_EQ(advanceTime(0.9f, 0.2f, 1.0f, false, 0.0f, 1.0f), 1.0f);
  EXPECT_FLOAT_EQ(advanceTime(0.1f, 0.2f, -1.0f, false, 0.0f, 1.0f), 0.0f);
  EXPECT_NEAR(advanceTime(0.25f, 0.5f, 1.0f, false, 0.0f, 1.0f), 0.75f, 1e-6f);
}

TEST(AdvanceTime, EmptyClipStaysAtStart) {
  EXPECT_FLOAT_EQ(advanceTime(3.0f, 1.0f, 1.0f, true, 2.0f, 2.0f), 2.0f);
  EXPECT_FLOAT_EQ(advanceTime(3.0f, 1.0f, 1.0f, false, 2.0f, 1.0f), 2.0f);
}

}  // namespace
}  // namespace ossa::anim
