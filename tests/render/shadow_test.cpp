// The shadow pass (RenderSettings::shadows): the key light's shadow map,
// sampled with 3x3 PCF, darkens the ground plane under the character; off by
// default, where frames stay as they were (the golden tests).
#include <gtest/gtest.h>

#include <algorithm>

#include "ossa/anim/ik.hpp"
#include "ossa/render/camera.hpp"
#include "ossa/render/scene_renderer.hpp"
#include "support/brdf.hpp"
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

namespace ossa {
namespace {

// The ground against its formula: with shadows off a ground pixel is
// ground_color * tile * light_color / pi * max(n . -L, 0) (no environment), tile in [0.82, 1] (the
// 1 m tiles of ground.frag), for the flat ground and a ground tilted by 25 degrees, whose
// light differs because its normal does.
TEST(RenderGround, ShadesAsItsNormalSaysFlatAndTilted) {
  OSSA_REQUIRE_GPU(gpu);
  auto asset = test::importFile(test::sampleCharacter());
  ASSERT_TRUE(asset) << asset.error().str();
  auto model = createModelResources(*gpu, std::move(*asset));
  ASSERT_TRUE(model) << model.error().str();
  World world;
  spawnCharacter(world, *model, Trs{}, (*model)->findClip("idle"));
  updateScene(world, 0.0f);
  Orbit orbit = Orbit::framing(posedBounds(world), 0.6f, 0.5f, 0.5f);
  orbit.distance *= 1.6f;
  for (const float tilt : {0.0f, 25.0f}) {
    RenderSettings settings;
    settings.ground = true;
    settings.ground_height = 0.0f;
    settings.ground_normal = tiltedGroundNormal(tilt);
    SceneRenderer renderer;
    constexpr int kW = 256, kH = 256;
    const gpu::FrameDesc frame = renderer.build(world, orbit.camera(), 1.0f, settings);
    ASSERT_GT(frame.ground.w, 0.0f);
    gpu::ImageRgba8 img;
    ASSERT_TRUE(gpu->renderOffscreen(frame, kW, kH, &img).ok());
    test::dump(img, tilt == 0.0f ? "ground_flat" : "ground_tilted");
    const vec3 n = frame.ground_normal;
    const vec3 lit = frame.light_color / test::kPi * std::max(glm::dot(n, -glm::normalize(frame.light_dir)), 0.0f);
    const vec3 v = glm::normalize(glm::cross(vec3(1, 0, 0), n)), u = glm::cross(n, v);  // the square's axes
    int checked = 0;
    for (const vec2 at : {vec2(-0.7f, 0.7f), vec2(0.7f, 0.7f), vec2(-0.7f, 0.5f), vec2(0.7f, 0.5f)}) {
      const vec3 p = vec3(frame.ground) + frame.ground.w * (at.x * u + at.y * v);  // near side, clear of the character
      const vec2 px = projectToPixel(frame.proj * frame.view, p, kW, kH);
      if (px.x < 1 || px.y < 1 || px.x >= kW - 1 || px.y >= kH - 1) continue;
      const auto c = img.at(int(px.x), int(px.y));
      for (int k = 0; k < 3; ++k) {
        const float lo = 255.0f * test::toSrgb(0.82f * frame.ground_color[k] * lit[k]),
                    hi = 255.0f * test::toSrgb(frame.ground_color[k] * lit[k]);
        EXPECT_GE(c[k] + 2.0f, lo) << "tilt " << tilt << " at " << px.x << "," << px.y;
        EXPECT_LE(c[k] - 2.0f, hi) << "tilt " << tilt << " at " << px.x << "," << px.y;
      }
      ++checked;
    }
    EXPECT_GE(checked, 2) << "tilt " << tilt;
  }
  test::expectNoValidationMessages(*gpu);
}

}  // namespace
}  // namespace ossa
