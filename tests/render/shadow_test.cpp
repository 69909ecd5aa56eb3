// The shadow pass (RenderSettings::shadows): the key light's shadow map,
// sampled with 3x3 PCF, darkens the ground plane under the character; off by
// default, where frames stay as they were (the golden tests).
#include <gtest/gtest.h>

#include "ossa/render/camera.hpp"
#include "ossa/render/scene_renderer.hpp"
#include "support/gpu_fixture.hpp"
#include "support/model_fixture.hpp"

namespace ossa {
namespace {

TEST(RenderShadow, TheCharacterShadowsTheGround) {
  OSSA_REQUIRE_GPU(gpu);
  auto asset = test::importFile(test::sampleCharacter());
  ASSERT_TRUE(asset) << asset.error().str();
  auto model = createModelResources(*gpu, std::move(*asset));
  ASSERT_TRUE(model) << model.error().str();
  World world;
  spawnCharacter(world, *model, Trs{}, (*model)->findClip("walk"));
  updateScene(world, 0.3f);
  Orbit orbit = Orbit::framing(posedBounds(world), 0.6f, 0.5f, 0.2f);
  orbit.distance *= 1.2f;  // room for the ground around the feet
  RenderSettings settings;
  settings.shadows = true;
  settings.ground = true;
  SceneRenderer renderer;
  constexpr int kW = 256, kH = 256;
  gpu::FrameDesc frame = renderer.build(world, orbit.camera(), 1.0f, settings);
  ASSERT_TRUE(frame.shadows);
  ASSERT_GT(frame.ground.w, 0.0f);
  gpu::ImageRgba8 shadowed, unshadowed;
  ASSERT_TRUE(gpu->renderOffscreen(frame, kW, kH, &shadowed).ok());
  frame.shadows = false;  // the same ground, lit everywhere
  ASSERT_TRUE(gpu->renderOffscreen(frame, kW, kH, &unshadowed).ok());
  test::dump(shadowed, "shadow_on");
  test::dump(unshadowed, "shadow_off");
  int darker = 0, lighter = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const int a = shadowed.at(x, y)[1], b = unshadowed.at(x, y)[1];
      if (a + 20 < b) ++darker;
      if (a > b + 2) ++lighter;
    }
  EXPECT_GT(darker, kW * kH / 500) << "no shadow on the ground";
  EXPECT_EQ(lighter, 0) << "a shadow only darkens";
  test::expectNoValidationMessages(*gpu);
}

TEST(RenderShadow, OffByDefaultWithNoGround) {
  World world;
  SceneRenderer renderer;
  const gpu::FrameDesc& f = renderer.build(world, Camera{}, 1.0f);
  EXPECT_FALSE(f.shadows);
  EXPECT_EQ(f.ground.w, 0.0f);
}

}  // namespace
}  // namespace ossa
