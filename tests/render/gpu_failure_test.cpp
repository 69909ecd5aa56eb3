// Device failures are errors, not crashes: an out-of-memory while growing the
// joint-palette buffer, while creating a mesh or an offscreen target.
#include <gtest/gtest.h>

#include "ossa/gpu/gpu_testing.hpp"
#include "support/gpu_fixture.hpp"

namespace ossa {
namespace {

MeshData triangle() {
  MeshData m;
  m.name = "tri";
  m.positions = {{-0.5f, -0.5f, 0}, {0.5f, -0.5f, 0}, {0, 0.5f, 0}};
  m.normals.assign(3, vec3(0, 0, 1));
  m.indices = {0, 1, 2};
  return m;
}

TEST(GpuFailure, PaletteGrowthOutOfMemoryIsAnErrorAndTheGpuStaysUsable) {
  OSSA_REQUIRE_GPU(gpu);
  auto mesh = gpu->createMesh(triangle());
  ASSERT_TRUE(mesh);
  std::vector<mat4> palettes(100000, mat4(1.0f));  // far past the initial 256-matrix buffer
  gpu::DrawItem d{*mesh, {}, vec4(1), 0, 1, 1, true};
  gpu::FrameDesc f;
  f.draws = std::span<const gpu::DrawItem>(&d, 1);
  f.palettes = palettes;
  ASSERT_TRUE(gpu->renderOffscreen(f, 32, 32, nullptr).ok());  // warm: target exists

  gpu::testing::injectAllocationFailure(*gpu, 0);
  std::vector<mat4> bigger(400000, mat4(1.0f));
  f.palettes = bigger;
  auto st = gpu->renderOffscreen(f, 32, 32, nullptr);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, Errc::out_of_memory);
  EXPECT_NE(st.error().message.find("joint_palette"), std::string::npos) << st.error().message;
  EXPECT_NE(st.error().message.find("VK_ERROR_OUT_OF_DEVICE_MEMORY"), std::string::npos);

  // The old buffer is intact: a frame that fits still renders, and pixels come back.
  gpu::testing::injectAllocationFailure(*gpu, -1);
  f.palettes = palettes;
  gpu::ImageRgba8 img;
  EXPECT_TRUE(gpu->renderOffscreen(f, 32, 32, &img).ok());
  EXPECT_EQ(img.width, 32);
  test::expectNoValidationMessages(*gpu);
}

TEST(GpuFailure, MeshAndTargetAllocationFailuresAreErrors) {
  OSSA_REQUIRE_GPU(gpu);
  // A mesh needs two memory requests, vertex buffer and index buffer (their bytes go through
  // the staging ring). After the second fails, the vertex copy already recorded must not run
  // on the freed buffer (the validation layer would say so).
  for (std::int64_t n : {0, 1}) {
    gpu::testing::injectAllocationFailure(*gpu, n);
    auto mesh = gpu->createMesh(triangle());
    ASSERT_FALSE(mesh) << "n=" << n;
    EXPECT_EQ(mesh.error().code, Errc::out_of_memory);
    EXPECT_NE(mesh.error().message.find("injected failure"), std::string::npos) << mesh.error().message;
  }
  gpu::testing::injectAllocationFailure(*gpu, 2);
  EXPECT_TRUE(gpu->createMesh(triangle()));
  gpu::testing::injectAllocationFailure(*gpu, 0);
  gpu::FrameDesc f;
  auto st = gpu->renderOffscreen(f, 640, 480, nullptr);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, Errc::out_of_memory);
  gpu::testing::injectAllocationFailure(*gpu, -1);
  EXPECT_TRUE(gpu->renderOffscreen(f, 640, 480, nullptr).ok());
  test::expectNoValidationMessages(*gpu);
}

}  // namespace
}  // namespace ossa
