// Levels of detail off the critical path: LodBuild on its worker, LodMeter's
// pose-at-a-time measurement, adoptLod's switch, and the renderer's use of
// per-clip errors that are not measured yet.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <chrono>
#include <new>
#include <stdexcept>
#include <string_view>
#include <thread>

#include "ossa/render/camera.hpp"
#include "ossa/render/lod_build.hpp"
#include "ossa/render/mesh_lod.hpp"
#include "ossa/render/scene_renderer.hpp"
#include "support/gpu_fixture.hpp"
#include "support/model_fixture.hpp"

namespace ossa {
namespace {

std::shared_ptr<const ModelResources> sampleCpu() {
  auto asset = test::importFile(test::sampleCharacter());
  EXPECT_TRUE(asset.ok());
  auto model = createModelResourcesCpu(std::move(*asset));
  EXPECT_TRUE(model.ok());
  return *model;
}

const ClipLodError* find(const ClipLodErrors& m, const AnimationClip* clip) {
  for (const ClipLodError& c : m.clips)
    if (c.clip == clip) return &c;
  return nullptr;
}

TEST(LodBuild, MeasuresAClipOnlyOnceItIsAskedForAndMatchesTheBuildThatWaits) {
  const auto model = sampleCpu();
  ASSERT_GE(model->clips.size(), 2u);
  LodBuild background(model, LodBuild::Mode::background);
  background.waitReady();
  ASSERT_TRUE(background.status().ok()) << background.status().error().str();
  auto first = background.measured();
  ASSERT_TRUE(first);
  EXPECT_EQ(first->clips.size(), 1u) << "only the rest pose before any clip is asked for";
  EXPECT_FALSE(first->any_clip);
  const auto& walk = model->clips[0];
  background.request(walk);
  background.request(walk);  // asked twice, measured once
  background.waitIdle();
  auto second = background.measured();
  ASSERT_EQ(second->clips.size(), 2u);
  EXPECT_TRUE(second->any_clip);
  const ClipLodError* measured = find(*second, walk.get());
  ASSERT_TRUE(measured);
  EXPECT_GT(measured->error[1], first->clips[0].error[1]) << "a clip's poses should cost more than the rest pose";
  for (std::size_t k = 0; k < kMaxLodLevels; ++k) EXPECT_GE(second->bound[k], measured->error[k]);

  LodBuild waited(model, LodBuild::Mode::wait);
  ASSERT_TRUE(waited.ready());
  auto all = waited.measured();
  EXPECT_EQ(all->clips.size(), model->clips.size() + 1) << "waiting measures every clip";
  ASSERT_EQ(waited.parts().size(), background.parts().size());
  for (std::size_t p = 0; p < waited.parts().size(); ++p) {
    EXPECT_EQ(waited.parts()[p].levels, background.parts()[p].levels);
    EXPECT_EQ(waited.parts()[p].gpu.indices, background.parts()[p].gpu.indices);
  }
  const ClipLodError* same = find(*all, walk.get());
  ASSERT_TRUE(same);
  EXPECT_EQ(same->error, measured->error) << "the worker measures what the caller would";
}

TEST(LodBuild, ClipsThatShareTheirKeysAreBoundOnceAndGetOneClipsErrors) {
  auto asset = test::importFile(test::sampleCharacter());
  ASSERT_TRUE(asset.ok());
  ASSERT_FALSE(asset->clips.empty());
  ClipData twin = asset->clips[0];  // a copy shares the keys' buffers, as a file's repeated clip does
  twin.name = "twin";
  asset->clips.push_back(twin);
  auto model = createModelResourcesCpu(std::move(*asset));
  ASSERT_TRUE(model.ok()) << model.error().str();
  const auto& first = (*model)->clips.front();
  const auto& again = (*model)->clips.back();
  ASSERT_EQ(again->name(), "twin");
  EXPECT_TRUE(again->sharesKeys(*first));
  EXPECT_TRUE(again->playsLike(*first));
  EXPECT_FALSE((*model)->clips[1]->sharesKeys(*first)) << "other clips keep their own keys";
  LodBuild waited(*model, LodBuild::Mode::wait);
  auto all = waited.measured();
  ASSERT_TRUE(all);
  const ClipLodError *a = find(*all, first.get()), *b = find(*all, again.get());
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->error, b->error);
  EXPECT_GT(b->error[1], 0.0f);
}

// Skin-aware levels (LodOptions::influence_step, skin_bend): the sample's limbs have rings that
// are collinear at rest and carry the weight gradient from one joint to the next. Removed for
// free at rest, they cost centimetres once a limb bends: simplified by position alone, `wave`
// (the clip that moves most) strays 9.6 cm at level 1. Kept apart by influence set and
// simplified in a bent pose, levels 1-3 must stray at most 2/3 as far in sum in `walk` and 1/3
// in `wave` (0.61 and 0.18 when written), and at most half as far at level 1 in `wave`.
TEST(LodBuild, SkinAwareLevelsStrayLessInTheClipsThatMove) {
  const auto model = sampleCpu();
  LodOptions plain;
  plain.influence_step = 0.0f;
  plain.skin_bend = 0.0f;
  const LodBuild aware(model, LodBuild::Mode::wait), positional(model, LodBuild::Mode::wait, plain);
  ASSERT_TRUE(aware.status().ok() && positional.status().ok());
  ASSERT_GE(aware.parts().at(0).levels, 4);
  ASSERT_GE(positional.parts().at(0).levels, 4);
  const auto a = aware.measured(), p = positional.measured();
  for (const char* name : {"walk", "wave"}) {
    const auto clip = model->findClip(name);
    ASSERT_TRUE(clip) << name;
    const ClipLodError *ea = find(*a, clip.get()), *ep = find(*p, clip.get());
    ASSERT_TRUE(ea && ep) << name;
    float sum_a = 0.0f, sum_p = 0.0f;
    for (std::size_t k = 1; k < 4; ++k) {
      std::printf("%s level %zu: %.4f -> %.4f\n", name, k, double(ep->error[k]), double(ea->error[k]));
      sum_a += ea->error[k];
      sum_p += ep->error[k];
    }
    const bool wave = std::string_view(name) == "wave";
    EXPECT_LE(sum_a, (wave ? 1.0f / 3.0f : 2.0f / 3.0f) * sum_p) << name;
    if (wave) {
      EXPECT_LE(ea->error[1], 0.5f * ep->error[1]);
    }
  }
}

TEST(LodBuild, AFailureOnTheWorkerReachesTheCaller) {
  const auto model = sampleCpu();
  for (bool bad_alloc : {true, false}) {
    LodBuild build(model, LodBuild::Mode::background, {}, [&](const MeshData&, const LodOptions&) -> MeshLod {
      if (bad_alloc) throw std::bad_alloc();
      throw std::runtime_error("the simplifier broke");
    });
    build.waitReady();
    const Status st = build.status();
    ASSERT_FALSE(st.ok());
    EXPECT_NE(st.error().message.find("levels of detail"), std::string::npos) << st.error().message;
    EXPECT_NE(st.error().message.find(bad_alloc ? "out of memory" : "the simplifier broke"), std::string::npos)
        << st.error().message;
    EXPECT_FALSE(build.measured()) << "no errors from a failed build";
    build.request(model->clips[0]);  // ignored, no hang
    build.waitIdle();
  }
}

TEST(LodBuild, DestroyedWhileBuildingStopsTheWorker) {
  const auto model = sampleCpu();
  std::atomic<bool> started{false}, saw_cancel{false};
  {
    LodBuild build(model, LodBuild::Mode::background, {}, [&](const MeshData&, const LodOptions& o) {
      started = true;
      while (!o.cancel->load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      saw_cancel = true;
      return MeshLod{};
    });
    while (!started) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    EXPECT_FALSE(build.ready());
  }  // the destructor stops and joins the worker
  EXPECT_TRUE(saw_cancel);
}

TEST(LodBuild, DestroyedWhileMeasuringAClipIsClean) {
  const auto model = sampleCpu();
  LodBuild build(model, LodBuild::Mode::background);
  build.waitReady();
  for (const auto& clip : model->clips) build.request(clip);
  // Destroyed with clips pending and one being measured (ASan checks the shutdown in CI).
}

TEST(LodMeter, PoseAtATimeEqualsTheKeptPoses) {
  const auto model = sampleCpu();
  const MeshData& mesh = *model->parts[0].mesh;
  std::vector<std::vector<vec3>> poses;
  for (float angle : {0.3f, -0.6f, 1.1f}) {
    std::vector<vec3> p(mesh.positions.size());
    const mat4 twist = glm::rotate(mat4(1.0f), angle, vec3(0, 1, 0));
    for (std::size_t i = 0; i < p.size(); ++i) {
      const vec3 m = vec3(mesh.skin.bind_shape * vec4(mesh.positions[i], 1.0f));
      p[i] = m.y > 1.0f ? vec3(twist * vec4(m, 1.0f)) : m;  // the upper body turns, the rest stays
    }
    poses.push_back(std::move(p));
  }
  LodOptions kept;
  kept.pose_sets = {poses};
  const MeshLod with = buildMeshLod(mesh, kept);
  const MeshLod without = buildMeshLod(mesh);
  ASSERT_GT(without.levels, 2);
  ASSERT_EQ(with.gpu.indices, without.gpu.indices) << "poses change a level's errors, not its triangles";
  LodMeter meter(mesh, without);
  std::array<float, kMaxLodLevels> posed{};
  for (const auto& p : poses) meter.add(p, posed);
  meter.add(std::vector<vec3>(3), posed);  // the wrong size: skipped
  float running = 0.0f;
  for (int k = 1; k < without.levels; ++k) {
    const auto ks = std::size_t(k);
    running = std::max({running, without.bind_error[ks], posed[ks]});
    EXPECT_FLOAT_EQ(running, with.set_error[0][ks]) << "level " << k;
  }
  EXPECT_GT(posed[1], 0.0f);
}

/// A feed the test controls: what it lists, and which clips were asked for.
struct TestFeed final : ClipLodFeed {
  std::shared_ptr<const ClipLodErrors> list;
  std::vector<const AnimationClip*> asked;
  std::shared_ptr<const ClipLodErrors> measured() const override { return list; }
  void request(const std::shared_ptr<const AnimationClip>& clip) override { asked.push_back(clip.get()); }
};

TEST(LodBuild, AClipNotMeasuredYetIsAskedForAndDrawnByTheBoundOrAtFullDetail) {
  const auto model = sampleCpu();
  World world;
  Trs far;
  far.translation = vec3(0.0f, 0.0f, -60.0f);
  const Entity root = spawnCharacter(world, model, far, model->clips[0]);
  auto feed = std::make_shared<TestFeed>();
  ClipLodErrors rest;
  rest.clips.push_back({nullptr, {0.0f, 0.001f, 0.002f, 0.004f, 0.008f, 0.016f}});
  rest.bound = rest.clips[0].error;
  feed->list = std::make_shared<const ClipLodErrors>(rest);
  CharacterLod& lod = world.get<CharacterLod>(root);
  lod.levels = kMaxLodLevels;
  lod.feed = feed;
  updateScene(world, 0.0f);
  Camera camera;
  camera.eye = vec3(0.0f, 1.0f, 3.0f);
  camera.target = vec3(0.0f, 1.0f, 0.0f);
  SceneRenderer renderer;
  RenderSettings settings;
  settings.viewport_height = 360;
  renderer.build(world, camera, 16.0f / 9.0f, settings);
  EXPECT_EQ(renderer.crowdStats().per_level[0], 1u) << "no clip measured: full detail";
  ASSERT_EQ(feed->asked.size(), 1u);
  EXPECT_EQ(feed->asked[0], model->clips[0].get());

  ClipLodErrors other = rest;  // another clip measured: its bound stands in
  other.clips.push_back({model->clips[1].get(), rest.clips[0].error});
  other.any_clip = true;
  feed->list = std::make_shared<const ClipLodErrors>(other);
  renderer.build(world, camera, 16.0f / 9.0f, settings);
  EXPECT_EQ(renderer.crowdStats().per_level[0], 0u) << "the bound over the measured clips picks a coarser level";
}

TEST(AdoptLod, TheCharactersSwitchToTheChainOnceItIsReady) {
  OSSA_REQUIRE_GPU(gpu);
  auto asset = test::importFile(test::sampleCharacter());
  ASSERT_TRUE(asset.ok());
  UploadOptions upload;
  upload.lod_in_background = true;
  auto loaded = createModelResources(*gpu, std::move(*asset), upload);
  ASSERT_TRUE(loaded.ok()) << loaded.error().str();
  std::shared_ptr<const ModelResources> model = *loaded;
  EXPECT_TRUE(model->lod_pending);
  EXPECT_EQ(model->lod.levels, 1) << "level 0 only until the chain is adopted";
  World world;
  const Entity root = spawnCharacter(world, model, Trs{}, model->clips[0]);
  const MeshHandle before = model->parts[0].gpu_mesh;
  model->lod_build->waitReady();
  auto adopted = adoptLod(*gpu, world, model);
  ASSERT_TRUE(adopted.ok()) << adopted.error().str();
  ASSERT_NE(adopted->get(), model.get());
  EXPECT_FALSE((*adopted)->lod_pending);
  EXPECT_GT((*adopted)->lod.levels, 1);
  EXPECT_NE((*adopted)->parts[0].gpu_mesh.id, before.id);
  EXPECT_GT(world.get<CharacterLod>(root).levels, 1);
  EXPECT_TRUE(world.get<CharacterLod>(root).feed);
  for (auto [e, sm] : world.view<const SkinnedMesh>()) {
    (void)e;
    bool adopted_mesh = false;
    for (const auto& part : (*adopted)->parts) adopted_mesh |= sm.mesh.id == part.gpu_mesh.id;
    EXPECT_TRUE(adopted_mesh) << "every part draws the adopted mesh";
  }
  auto again = adoptLod(*gpu, world, *adopted);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->get(), adopted->get()) << "adopted once";
  // GPU skinning reads back in the mesh's numbering through the new vertex order.
  updateScene(world, 0.0f);
  for (auto [e, sm] : world.view<const SkinnedMesh>()) {
    (void)e;
    std::vector<mat4> palette(sm.palette.begin(), sm.palette.end());
    auto gpu_pos = gpu->skinOnGpu(sm.mesh, palette);
    ASSERT_TRUE(gpu_pos.ok()) << gpu_pos.error().str();
    const auto cpu = test::cpuSkin(*sm.data, sm.palette);
    ASSERT_EQ(gpu_pos->size(), cpu.size());
    for (std::size_t i = 0; i < cpu.size(); i += 97) EXPECT_NEAR(glm::distance((*gpu_pos)[i], cpu[i]), 0.0f, 1e-4f);
    break;
  }
}

}  // namespace
}  // namespace ossa
