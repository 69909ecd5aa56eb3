// Vertex colours reach the screen: a COLLADA triangle with a COLOR input
// (tests/data/vertex_colors.dae: red, green and blue corners, unlit) is read
// into MeshData::colors, uploaded by createModelResources and drawn with them.
#include <gtest/gtest.h>

#include <filesystem>

#include "ossa/render/camera.hpp"
#include "ossa/render/scene_renderer.hpp"
#include "support/gpu_fixture.hpp"
#include "support/model_fixture.hpp"

namespace ossa {
namespace {

std::filesystem::path vertexColorsFile() { return std::filesystem::path(OSSA_SOURCE_DIR) / "tests/data/vertex_colors.dae"; }

TEST(VertexColor, TheColladaColorInputFillsTheMeshColours) {
  auto asset = test::importFile(vertexColorsFile());
  ASSERT_TRUE(asset) << asset.error().str();
  ASSERT_EQ(asset->meshes.size(), 1u);
  const MeshData& m = asset->meshes[0];
  ASSERT_EQ(m.colors.size(), m.positions.size());
  for (std::size_t i = 0; i < m.positions.size(); ++i) {  // red at x = -1, green at x = 1, blue on top
    const vec4 want = m.positions[i].y > 1.0f ? vec4(0, 0, 1, 1) : m.positions[i].x < 0.0f ? vec4(1, 0, 0, 1) : vec4(0, 1, 0, 1);
    EXPECT_EQ(m.colors[i], want) << "vertex " << i;
  }
}

TEST(VertexColor, ATriangleRendersWithItsCornerColours) {
  OSSA_REQUIRE_GPU(gpu);
  auto asset = test::importFile(vertexColorsFile());
  ASSERT_TRUE(asset) << asset.error().str();
  const MeshData mesh = asset->meshes.at(0);
  auto model = createModelResources(*gpu, std::move(*asset));
  ASSERT_TRUE(model) << model.error().str();
  World world;
  spawnCharacter(world, *model, Trs{}, nullptr);
  updateScene(world, 0.0f);
  Orbit orbit = Orbit::framing(posedBounds(world));
  orbit.yaw = 0.0f;  // looking down -Z at the triangle's front
  orbit.pitch = 0.0f;
  const Camera camera = orbit.camera();
  constexpr int kSize = 128;
  SceneRenderer renderer;
  gpu::ImageRgba8 img;
  ASSERT_TRUE(renderer.renderOffscreen(*gpu, world, camera, kSize, kSize, &img).ok());
  const mat4 clip = projectionMatrix(camera, 1.0f) * viewMatrix(camera);
  vec3 centroid(0.0f);
  for (const vec3& p : mesh.positions) centroid += p / float(mesh.positions.size());
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    // A point near corner i, inside the triangle: mostly that corner's colour.
    const vec4 c = clip * vec4(glm::mix(centroid, mesh.positions[i], 0.8f), 1.0f);
    const int x = int((c.x / c.w + 1.0f) * 0.5f * kSize), y = int((c.y / c.w + 1.0f) * 0.5f * kSize);
    ASSERT_TRUE(x >= 0 && x < kSize && y >= 0 && y < kSize) << "corner " << i << " is in the frame";
    const std::uint8_t* px = img.at(x, y);
    const vec4 want = glm::mix(vec4(1.0f / 3.0f), mesh.colors[i], 0.8f);  // linear, interpolated
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(px[k], test::toSrgb(want[k]) * 255.0f, 20.0f) << "corner " << i << " channel " << k;
  }
  if (HasFailure()) test::dump(img, "vertex_colors");
  test::expectNoValidationMessages(*gpu);
}

}  // namespace
}  // namespace ossa
