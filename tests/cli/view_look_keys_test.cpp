// The viewer's look keys on a ViewState (app/view_actions.cpp, no window): E the
// environment's light, V the background, M the tone mapper, [ and ] the exposure.
#include <gtest/gtest.h>

#include <GLFW/glfw3.h>

#include "view_state.hpp"

namespace ossa::app {
namespace {

TEST(ViewLookKeys, ToggleTheEnvironmentCycleTheToneMapperAndStepTheExposure) {
  ViewState s;
  s.settings.tonemap = gpu::Tonemap::neutral;
  onKeyPress(s, GLFW_KEY_M, false);
  EXPECT_EQ(s.settings.tonemap, gpu::Tonemap::aces);
  onKeyPress(s, GLFW_KEY_M, false);
  EXPECT_EQ(s.settings.tonemap, gpu::Tonemap::none);
  onKeyPress(s, GLFW_KEY_M, false);
  EXPECT_EQ(s.settings.tonemap, gpu::Tonemap::neutral);

  const float light = s.settings.environment_intensity;
  ASSERT_GT(light, 0.0f);
  onKeyPress(s, GLFW_KEY_E, false);
  EXPECT_EQ(s.settings.environment_intensity, 0.0f);
  onKeyPress(s, GLFW_KEY_E, false);
  EXPECT_EQ(s.settings.environment_intensity, light);

  const bool background = s.settings.environment_background;
  onKeyPress(s, GLFW_KEY_V, false);
  EXPECT_NE(s.settings.environment_background, background);

  onKeyPress(s, GLFW_KEY_RIGHT_BRACKET, false);
  onKeyPress(s, GLFW_KEY_RIGHT_BRACKET, false);
  onKeyPress(s, GLFW_KEY_LEFT_BRACKET, false);
  EXPECT_FLOAT_EQ(s.settings.exposure, 0.5f);
  for (int i = 0; i < 100; ++i) onKeyPress(s, GLFW_KEY_LEFT_BRACKET, false);
  EXPECT_FLOAT_EQ(s.settings.exposure, -16.0f) << "the exposure stays within the flag's range";
  EXPECT_EQ(keyFromName("LEFT_BRACKET"), GLFW_KEY_LEFT_BRACKET) << "scripts can press it";
}

}  // namespace
}  // namespace ossa::app
