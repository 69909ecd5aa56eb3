// The pipeline cache builds each PipelineKey's pipeline on first use and never again:
// a frame with the same draws as the last builds none, a new key value exactly one (lit_lod
// included: an opaque draw at FrameDesc::lod_shading_level or coarser), and
// GpuOptions::eager_pipelines has the common keys built before the first frame.
#include <gtest/gtest.h>

#include <cstdlib>

#include "ossa/gpu/gpu_testing.hpp"
#include "ossa/render/camera.hpp"
#include "support/gpu_fixture.hpp"
#include "support/sphere.hpp"

namespace ossa {
namespace {

/// One sphere, lit, into a 64 x 64 target: the draws every frame of these tests starts from.
struct SphereFrame {
  gpu::FrameDesc frame;
  gpu::DrawItem draws[2];
  mat4 identity{1.0f};

  explicit SphereFrame(MeshHandle mesh) {
    Camera cam;
    cam.eye = {0.0f, 0.5f, 3.0f};
    cam.target = {0.0f, 0.0f, 0.0f};
    frame.view = viewMatrix(cam);
    frame.proj = projectionMatrix(cam, 1.0f);
    frame.light_dir = glm::normalize(vec3(-0.3f, -0.6f, -0.75f));
    frame.palettes = std::span<const mat4>(&identity, 1);
    draws[0] = {mesh, {}, vec4(0.8f, 0.3f, 0.2f, 1.0f), 0, 1, 1, false};
    draws[1] = draws[0];
    frame.draws = draws;
  }
};

/// Pipelines that rendering `f` built.
std::uint64_t buildsOf(gpu::Gpu& gpu, const gpu::FrameDesc& f) {
  const std::uint64_t before = gpu::testing::pipelineBuilds(gpu);
  EXPECT_TRUE(gpu.renderOffscreen(f, 64, 64, nullptr).ok());
  return gpu::testing::pipelineBuilds(gpu) - before;
}

TEST(PipelineCache, SameDrawsBuildNothingAndANewKeyValueBuildsOne) {
  OSSA_REQUIRE_GPU(gpu);
  auto mesh = gpu->createMesh(test::uvSphere(8, 12));
  ASSERT_TRUE(mesh);
  SphereFrame s(*mesh);
  EXPECT_GE(buildsOf(*gpu, s.frame), 1u) << "the first frame's pipeline is built on first use";
  EXPECT_EQ(buildsOf(*gpu, s.frame), 0u) << "a second frame with the same draws";

  s.draws[1].shading.double_sided = true;  // cull mode: none
  EXPECT_EQ(buildsOf(*gpu, s.frame), 1u) << "a two-sided draw";
  s.draws[1].shading.alpha_mode = AlphaMode::mask;  // the same pipeline as opaque in the colour pass
  EXPECT_EQ(buildsOf(*gpu, s.frame), 0u) << "a mask draw";
  s.draws[1].shading.alpha_mode = AlphaMode::blend;
  EXPECT_EQ(buildsOf(*gpu, s.frame), 1u) << "a blended draw";
  EXPECT_EQ(buildsOf(*gpu, s.frame), 0u) << "the same draws again";
  s.frame.environment_background = true;
  EXPECT_EQ(buildsOf(*gpu, s.frame), 1u) << "the background pass";
  s.draws[1].lod = 1;
  EXPECT_EQ(buildsOf(*gpu, s.frame), 0u) << "a draw at level 1 without the shading level of detail";
  s.frame.lod_shading_level = 1;
  EXPECT_EQ(buildsOf(*gpu, s.frame), 0u) << "a blended draw at level 1: the blend pass keeps lit";
  s.draws[1].shading.alpha_mode = AlphaMode::opaque;
  EXPECT_EQ(buildsOf(*gpu, s.frame), 1u) << "an opaque draw at level 1: lit_lod";
  EXPECT_EQ(buildsOf(*gpu, s.frame), 0u) << "the same draws again";
  test::expectNoValidationMessages(*gpu);
}

TEST(PipelineCache, EagerPipelinesAreBuiltBeforeTheFirstFrame) {
  if (!gpu::Gpu::available()) GTEST_SKIP() << "no Vulkan device on this machine";
  gpu::GpuOptions o;
  o.require_validation = std::getenv("OSSA_NO_VALIDATION") == nullptr;
  o.eager_pipelines = true;
  auto gpu = gpu::Gpu::create(o);
  ASSERT_TRUE(gpu) << gpu.error().str();
  EXPECT_GT(gpu::testing::pipelineBuilds(**gpu), 0u);
  auto mesh = (*gpu)->createMesh(test::uvSphere(8, 12));
  ASSERT_TRUE(mesh);
  SphereFrame s(*mesh);
  s.frame.shadows = true;
  s.frame.ground = vec4(0.0f, 0.0f, 0.0f, 2.0f);
  s.draws[1].shading.alpha_mode = AlphaMode::blend;
  EXPECT_EQ(buildsOf(**gpu, s.frame), 0u) << "shadows, ground and a blended draw are common keys";
}

}  // namespace
}  // namespace ossa
