// Set 0 and the shadow map's transitions of a real Gpu, derived from what the recorder core
// and the default pass lists declare (PassBuilder): the derived layout is the set 0 the
// shaders were written against (common.glsl, skinned.vert), and the shadow map's write→read
// transition comes from the shadow pass's createsImage and the lit passes' reads.
#include <gtest/gtest.h>
#include <vulkan/vulkan.h>

#include "ossa/gpu/gpu_testing.hpp"
#include "support/gpu_fixture.hpp"

namespace ossa {
namespace {

TEST(PassDeclsGpu, TheDefaultListsDeriveTheSetZeroTheShadersRead) {
  OSSA_REQUIRE_GPU(gpu);
  constexpr std::uint32_t vs = VK_SHADER_STAGE_VERTEX_BIT, fs = VK_SHADER_STAGE_FRAGMENT_BIT;
  constexpr std::uint32_t storage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, uniform = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
                          image = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  // The bindings the shaders declare (docs/rendering.md, "Per-frame data"): binding, type, stages.
  const gpu::testing::FrameSetBinding expected[] = {
      {0, storage, vs},       // joint palettes
      {1, storage, vs},       // write-back output
      {2, uniform, vs | fs},  // FrameUniforms
      {3, storage, vs | fs},  // DrawData table
      {4, image, fs},         // the shadow map
      {5, storage, vs},       // morph weights
      {6, image, fs},         // the environment's specular map
      {7, image, fs}};        // the DFG table
  const auto got = gpu::testing::frameSetBindings(*gpu);
  ASSERT_EQ(got.size(), std::size(expected));
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].binding, expected[i].binding) << i;
    EXPECT_EQ(got[i].descriptor_type, expected[i].descriptor_type) << "binding " << got[i].binding;
    EXPECT_EQ(got[i].stages, expected[i].stages) << "binding " << got[i].binding;
  }
}

TEST(PassDeclsGpu, TheShadowMapIsTransitionedBetweenItsWriterAndItsReaders) {
  OSSA_REQUIRE_GPU(gpu);
  const auto transitions = gpu::testing::frameTransitions(*gpu);
  ASSERT_EQ(transitions.size(), 2u) << "one image made by a pass of the frame: the shadow map, before and after";
  const auto& before = transitions[0];
  const auto& after = transitions[1];
  EXPECT_EQ(before.pass, "shadow");
  EXPECT_FALSE(before.after);
  EXPECT_EQ(after.pass, "shadow");
  EXPECT_TRUE(after.after);
  EXPECT_EQ(after.from, std::uint32_t(VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL));
  EXPECT_EQ(after.to, std::uint32_t(VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL));
  EXPECT_EQ(after.dst_stages, std::uint32_t(VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT)) << "scene, blend and ground sample it";
  EXPECT_EQ(before.from, after.to);
  EXPECT_EQ(before.to, after.from);
}

}  // namespace
}  // namespace ossa
