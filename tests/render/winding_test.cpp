// Back-face culling draws single-sided materials from the front only, so the
// sample must be wound consistently: every triangle counter-clockwise seen
// from the side its normals face (MeshData::indices), and the sample drawn
// with culling is the picture drawn without (a closed mesh wound inside out
// would cover the same pixels, but show its far inside).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "ossa/render/camera.hpp"
#include "ossa/render/scene_renderer.hpp"
#include "support/gpu_fixture.hpp"
#include "support/model_fixture.hpp"

namespace ossa {
namespace {

/// Triangles of `m` whose winding (counter-clockwise = front) faces away from their vertex normals.
std::size_t trianglesWoundAgainstTheirNormals(const MeshData& m) {
  std::size_t against = 0;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const std::uint32_t a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
    const vec3 face = glm::cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]);
    const vec3 normal = m.normals[a] + m.normals[b] + m.normals[c];
    if (glm::dot(face, normal) < 0.0f) ++against;
  }
  return against;
}

TEST(Winding, EveryTriangleOfTheSampleIsCounterClockwiseAroundItsNormals) {
  auto asset = test::importFile(test::sampleCharacter());
  ASSERT_TRUE(asset) << asset.error().str();
  ASSERT_FALSE(asset->meshes.empty());
  for (const MeshData& m : asset->meshes) {
    ASSERT_EQ(m.normals.size(), m.positions.size()) << m.name;
    EXPECT_EQ(trianglesWoundAgainstTheirNormals(m), 0u) << m.name << " of " << m.triangleCount() << " triangles";
  }
}

/// Pixels where `a` and `b` differ by more than rounding in some channel.
std::size_t differing(const gpu::ImageRgba8& a, const gpu::ImageRgba8& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.pixels.size(); i += 4)
    n += std::abs(int(a.pixels[i]) - int(b.pixels[i])) > 8 || std::abs(int(a.pixels[i + 1]) - int(b.pixels[i + 1])) > 8 ||
         std::abs(int(a.pixels[i + 2]) - int(b.pixels[i + 2])) > 8;
  return n;
}

/// Pixels of `img` that are not the clear colour of `f`.
std::size_t covered(const gpu::ImageRgba8& img, const gpu::FrameDesc& f) {
  const vec4 clear = test::displayed(f.clear_color);
  std::size_t n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = img.at(x, y);
      bool same = true;
      for (int k = 0; k < 3; ++k) same = same && std::abs(int(p[k]) - int(std::lround(clear[k] * 255.0f))) <= 2;
      n += !same;
    }
  return n;
}

TEST(Winding, TheSampleCoversTheSamePixelsWithBackFacesCulledAsWithout) {
  OSSA_REQUIRE_GPU(gpu);
  auto asset = test::importFile(test::sampleCharacter());
  ASSERT_TRUE(asset) << asset.error().str();
  auto model = createModelResources(*gpu, std::move(*asset));
  ASSERT_TRUE(model) << model.error().str();
  World world;
  spawnCharacter(world, *model, Trs{}, (*model)->findClip("walk"));
  for (float yaw : {0.0f, 1.6f, 3.1f, 4.7f}) {
    updateScene(world, 0.25f);
    Orbit orbit = Orbit::framing(posedBounds(world));
    orbit.yaw = yaw;
    SceneRenderer renderer;
    gpu::FrameDesc f = renderer.build(world, orbit.camera(), 1.0f);
    ASSERT_TRUE(f.cull_back_faces) << "single-sided materials are culled";
    gpu::ImageRgba8 culled, both;
    ASSERT_TRUE(gpu->renderOffscreen(f, 160, 160, &culled).ok());
    f.cull_back_faces = false;
    ASSERT_TRUE(gpu->renderOffscreen(f, 160, 160, &both).ok());
    const std::size_t a = covered(culled, f), b = covered(both, f), d = differing(culled, both);
    std::printf("[ winding ] yaw %.1f: %zu pixels culled, %zu two-sided, %zu differ\n", double(yaw), a, b, d);
    EXPECT_GT(b, 1000u) << "the character is in the frame";
    // A silhouette sample may fall on a back face's edge only; an inverted triangle opens a hole
    // or shows a far inside.
    EXPECT_LE(b - a, b / 500) << "yaw " << yaw << ": culling opened holes (inverted triangles)";
    EXPECT_LE(d, b / 500) << "yaw " << yaw << ": culling changed the picture";
    if (HasFailure()) {
      test::dump(culled, "winding_culled");
      test::dump(both, "winding_two_sided");
    }
  }
  test::expectNoValidationMessages(*gpu);
}

}  // namespace
}  // namespace ossa
