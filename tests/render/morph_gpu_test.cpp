// Morph targets on the GPU (shaders/morph.glsl, read back through skinned.vert)
// against the CPU reference (MorphJob then SkinningJob), and in rendered frames.
#include <gtest/gtest.h>

#include <random>

#include <fstream>

#include "collada/morph_fixture.hpp"
#include "ossa/anim/morph_job.hpp"
#include "ossa/anim/skinning_job.hpp"
#include "ossa/anim/systems.hpp"
#include "ossa/ecs/world.hpp"
#include "ossa/render/scene_renderer.hpp"
#include "support/gpu_fixture.hpp"
#include "support/model_fixture.hpp"

namespace ossa {
namespace {

Result<ModelAsset> importDoc(const std::string& text) {
  static int counter = 0;
  const auto p = test::outDir() / ("morph_fixture_" + std::to_string(counter++) + ".dae");
  std::ofstream(p, std::ios::binary) << text;
  return test::importFile(p);
}

std::vector<vec3> cpuMorphSkin(const MeshData& m, std::span<const mat4> palette, std::span<const float> weights) {
  std::vector<vec3> mp(m.positions.size()), mn(m.normals.size()), out(m.positions.size()), on(m.normals.size());
  anim::MorphJob mj = anim::MorphJob::forMesh(m);
  mj.weights = weights;
  mj.out_positions = mp;
  mj.out_normals = mn;
  EXPECT_TRUE(mj.run());
  anim::SkinningJob sj = anim::SkinningJob::forMesh(m);
  sj.positions = mp;
  sj.normals = mn;
  sj.palette = palette;
  sj.out_positions = out;
  sj.out_normals = on;
  EXPECT_TRUE(sj.run());
  return out;
}

/// CPU = GPU within 1e-5 of the model's size for every mesh, at `time`, with
/// the given overrides; returns how far the morph moved a vertex from the base skin.
float compare(gpu::Gpu& gpu, const std::shared_ptr<const ModelResources>& model, float time,
              const std::vector<std::pair<std::size_t, float>>& overrides = {}) {
  World world;
  auto clip = model->clips.empty() ? nullptr : model->clips.front();
  Entity root = spawnCharacter(world, model, Trs{}, clip);
  auto& player = world.get<AnimationPlayer>(root);
  player.time = time;
  player.playing = false;
  MorphWeights* mw = world.try_get<MorphWeights>(root);
  EXPECT_NE(mw, nullptr);
  if (!mw) return 0.0f;
  for (auto [i, w] : overrides) mw->set(i, w);
  updateScene(world, 0.0f);
  const float size = std::max(model->bind_bounds.radius() * 2.0f, 1e-3f);
  float moved = 0.0f;
  for (auto [e, mesh] : world.view<const SkinnedMesh>()) {
    const auto cpu = cpuMorphSkin(*mesh.data, mesh.palette, mw->weights);
    const auto base = test::cpuSkin(*mesh.data, mesh.palette);
    auto g = gpu.skinOnGpu(mesh.mesh, mesh.palette, gpu::PaletteLayout::matrices, mw->weights);
    EXPECT_TRUE(g) << g.error().str();
    if (!g) return 0.0f;
    EXPECT_EQ(g->size(), cpu.size());
    float worst = 0.0f;
    for (std::size_t i = 0; i < cpu.size() && i < g->size(); ++i) {
      worst = std::max(worst, glm::length(cpu[i] - (*g)[i]));
      moved = std::max(moved, glm::length(cpu[i] - base[i]));
    }
    EXPECT_LE(worst, 1e-5f * size) << mesh.data->name << " at t=" << time;
  }
  return moved;
}

std::shared_ptr<const ModelResources> load(gpu::Gpu& gpu, Result<ModelAsset> asset) {
  EXPECT_TRUE(asset) << asset.error().str();
  if (!asset) return nullptr;
  auto model = createModelResources(gpu, std::move(*asset));
  EXPECT_TRUE(model) << model.error().str();
  return model ? *model : nullptr;
}

TEST(RenderMorph, GpuMatchesCpuOnEveryMorphFixture) {
  OSSA_REQUIRE_GPU(gpu);
  std::vector<test::MorphDocOptions> cases(6);
  cases[1].method = "RELATIVE";
  cases[2].use = "skin";
  cases[3].use = "nested";
  cases[4].weights = "2 -1";
  cases[5].use = "skin";
  cases[5].animations = test::weightAnimation("a0", "m-weights(0)", "0", "1") + test::weightAnimation("a1", "m/MORPH_WEIGHT(1)", "1", "0");
  for (const auto& c : cases) {
    auto model = load(*gpu, importDoc(test::morphDoc(c)));
    ASSERT_TRUE(model);
    for (float t : {0.0f, 0.3f, 1.0f}) EXPECT_GT(compare(*gpu, model, t), 0.1f) << c.use << " " << c.method;
    EXPECT_GT(compare(*gpu, model, 0.5f, {{0, 3.0f}, {1, -0.5f}}), 0.1f);
  }
  test::expectNoValidationMessages(*gpu);
}

TEST(RenderMorph, GpuMatchesCpuOnCorpusSkinOnMorph) {
  const auto f = test::corpus("KhronosGroup_COLLADA-CTS/StandardDataSets/collada/library_controllers/controller/morph/skin_on_morph/skin_on_morph.dae");
  if (!std::filesystem::exists(f)) GTEST_SKIP() << "corpus not found: " << f;
  OSSA_REQUIRE_GPU(gpu);
  auto model = load(*gpu, test::importFile(f));
  ASSERT_TRUE(model);
  EXPECT_GT(compare(*gpu, model, 0.0f), 1e-3f);
  test::expectNoValidationMessages(*gpu);
}

/// The sample character with `targets` random sparse targets (each `share` of its vertices).
ModelAsset withTargets(std::size_t targets, float share, unsigned seed) {
  auto asset = test::importFile(test::sampleCharacter());
  EXPECT_TRUE(asset);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> d(-0.05f, 0.05f);
  for (std::size_t t = 0; t < targets; ++t) {
    asset->morph_channels.push_back({"t" + std::to_string(t), 0.0f});
    for (MeshData& m : asset->meshes) {
      MorphTarget mt;
      mt.name = "t" + std::to_string(t);
      mt.channel = static_cast<std::int32_t>(t);
      const auto n = static_cast<std::uint32_t>(m.positions.size());
      const auto step = static_cast<std::uint32_t>(std::max(1.0f, 1.0f / share));
      for (std::uint32_t v = static_cast<std::uint32_t>(t) % step; v < n; v += step) {
        mt.vertices.push_back(v);
        mt.delta_positions.push_back({d(rng), d(rng), d(rng)});
        mt.delta_normals.push_back({d(rng), d(rng), d(rng)});
      }
      m.morph_targets.push_back(std::move(mt));
    }
  }
  EXPECT_TRUE(asset->validate()) << asset->validate().error().str();
  return std::move(*asset);
}

TEST(RenderMorph, HundredTargetsOnTheSampleCharacter) {
  OSSA_REQUIRE_GPU(gpu);
  auto model = load(*gpu, withTargets(100, 0.1f, 7));
  ASSERT_TRUE(model);
  std::vector<std::pair<std::size_t, float>> w;
  for (std::size_t i = 0; i < 100; i += 3) w.push_back({i, 0.01f * float(i) - 0.3f});
  EXPECT_GT(compare(*gpu, model, 0.4f, w), 1e-3f);
  test::expectNoValidationMessages(*gpu);
}

TEST(RenderMorph, MorphChangesTheRenderedFrame) {
  OSSA_REQUIRE_GPU(gpu);
  auto model = load(*gpu, importDoc(test::morphDoc()));
  ASSERT_TRUE(model);
  World world;
  Entity root = spawnCharacter(world, model, Trs{}, nullptr);
  Camera cam;
  cam.eye = vec3(0.5f, 0.5f, 4.0f);
  cam.target = vec3(0.5f, 0.5f, 0.0f);
  SceneRenderer r;
  gpu::ImageRgba8 a, b;
  world.get<MorphWeights>(root).set(0, 0.0f);
  world.get<MorphWeights>(root).set(1, 0.0f);
  updateScene(world, 0.0f);
  ASSERT_TRUE(r.renderOffscreen(*gpu, world, cam, 128, 128, &a));
  world.get<MorphWeights>(root).set(0, 1.0f);  // position 2 up by 1
  updateScene(world, 0.0f);
  ASSERT_TRUE(r.renderOffscreen(*gpu, world, cam, 128, 128, &b));
  test::dump(a, "morph_off");
  test::dump(b, "morph_on");
  std::size_t lit_a = 0, lit_b = 0;
  for (std::size_t i = 0; i < a.pixels.size(); i += 4) {
    const bool bg_a = a.pixels[i] < 40 && a.pixels[i + 1] < 40, bg_b = b.pixels[i] < 40 && b.pixels[i + 1] < 40;
    lit_a += bg_a ? 0 : 1;
    lit_b += bg_b ? 0 : 1;
  }
  EXPECT_GT(lit_a, 500u);                       // the quad is drawn
  EXPECT_GT(lit_b, lit_a + lit_a / 5);          // the morphed shape covers more of the image
  test::expectNoValidationMessages(*gpu);
}

}  // namespace
}  // namespace ossa
