// GPU skinning (the real skinned.vert, read back) against the CPU reference.
#include <gtest/gtest.h>

#include "ossa/anim/systems.hpp"
#include "ossa/ecs/world.hpp"
#include "support/gpu_fixture.hpp"
#include "support/model_fixture.hpp"

namespace ossa {
namespace {

struct Case {
  std::string path;  // absolute
  std::vector<float> times;
};

void compareCpuGpu(gpu::Gpu& gpu, const Case& c) {
  auto asset = test::importFile(c.path);
  ASSERT_TRUE(asset) << asset.error().str();
  auto model = createModelResources(gpu, std::move(*asset));
  ASSERT_TRUE(model) << model.error().str();
  const float size = std::max((*model)->bind_bounds.radius() * 2.0f, 1e-3f);
  ASSERT_FALSE((*model)->clips.empty()) << c.path;
  for (float t : c.times) {
    World world;
    Entity root = spawnCharacter(world, *model, Trs{}, (*model)->clips.front());
    auto& player = world.get<AnimationPlayer>(root);
    player.time = (*model)->clips.front()->start() + t;
    player.playing = false;
    updateScene(world, 0.0f);
    int meshes = 0;
    float moved = 0.0f;
    for (auto [e, mesh] : world.view<const SkinnedMesh>()) {
      const auto cpu = test::cpuSkin(*mesh.data, mesh.palette);
      auto gpu_pos = gpu.skinOnGpu(mesh.mesh, mesh.palette);
      ASSERT_TRUE(gpu_pos) << gpu_pos.error().str();
      ASSERT_EQ(gpu_pos->size(), cpu.size());
      float worst = 0.0f;
      for (std::size_t i = 0; i < cpu.size(); ++i) {
        worst = std::max(worst, glm::length(cpu[i] - (*gpu_pos)[i]));
        moved = std::max(moved, glm::length(cpu[i] - vec3(mesh.data->skin.bind_shape * vec4(mesh.data->positions[i], 1))));
      }
      EXPECT_LE(worst, 1e-5f * size) << c.path << " mesh " << mesh.data->name << " at t=" << t;
      ++meshes;
    }
    EXPECT_GT(meshes, 0);
    EXPECT_GT(moved, 0.0f) << "nothing moved: the comparison would be vacuous";
  }
}

TEST(RenderSkinning, GpuMatchesCpuOnSampleCharacter) {
  OSSA_REQUIRE_GPU(gpu);
  compareCpuGpu(*gpu, {test::sampleCharacter().string(), {0.0f, 0.4f, 1.3f}});
  test::expectNoValidationMessages(*gpu);
}

TEST(RenderSkinning, GpuMatchesCpuOnCorpus) {
  if (!std::filesystem::exists(OSSA_CORPUS_DIR)) GTEST_SKIP() << "corpus not found at " << OSSA_CORPUS_DIR;
  OSSA_REQUIRE_GPU(gpu);
  compareCpuGpu(*gpu, {test::corpus("SaschaWillems_Vulkan/data/models/astroboy/astroBoy_walk.dae").string(), {0.1f, 0.5f, 0.9f}});
  compareCpuGpu(*gpu, {test::corpus("rdiankov_collada-dom/dom/test/1.4/data/Seymour.dae").string(), {0.2f, 1.0f, 2.5f}});
  compareCpuGpu(*gpu, {test::corpus("TheThinMatrix_OpenGL-Animation/Resources/res/model.dae").string(), {0.1f, 0.3f, 0.7f}});
  test::expectNoValidationMessages(*gpu);
}

}  // namespace
}  // namespace ossa
