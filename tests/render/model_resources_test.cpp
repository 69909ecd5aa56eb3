// ModelResources: building a model for playback, clips from other files bound
// by joint name, spawning characters that share one asset.
#include <gtest/gtest.h>

#include "ossa/anim/systems.hpp"
#include <cmath>
#include <limits>

#include "support/gpu_fixture.hpp"
#include "support/model_fixture.hpp"
#include "support/sphere.hpp"
#include "ossa/assets/skin_influences.hpp"

namespace ossa {
namespace {

/// The sample character as a CPU-only model (no GPU needed).
Result<std::shared_ptr<const ModelResources>> sampleModel() {
  auto a = test::importFile(test::sampleCharacter());
  if (!a) return a.error();
  return createModelResourcesCpu(std::move(*a));
}

/// The sample twice made inconsistent: a NaN position, and an index past the vertices.
std::vector<ModelAsset> inconsistentSamples() {
  auto a = test::importFile(test::sampleCharacter());
  EXPECT_TRUE(a) << a.error().str();
  if (!a) return {};
  ModelAsset nan = *a, past = *a;
  nan.meshes.at(0).positions.at(7).y = std::numeric_limits<float>::quiet_NaN();
  past.meshes.at(0).indices.at(5) = std::uint32_t(past.meshes[0].positions.size());
  return {nan, past};
}

// An asset built by hand skips ImporterRegistry's validation; the upload checks it itself, so
// a NaN position or an index past the vertices is an error naming the mesh, not a crash in
// the levels of detail or a GPU buffer read out of range.
TEST(ModelResources, AnInconsistentHandBuiltAssetIsAnErrorOnUpload) {
  const std::vector<ModelAsset> bad = inconsistentSamples();
  ASSERT_EQ(bad.size(), 2u);
  for (const ModelAsset& asset : bad) {
    auto cpu = createModelResourcesCpu(asset);
    ASSERT_FALSE(cpu) << "the upload should refuse it";
    EXPECT_NE(cpu.error().message.find("the model is inconsistent: mesh 0"), std::string::npos) << cpu.error().str();
  }
  auto fine = test::importFile(test::sampleCharacter());
  ASSERT_TRUE(fine);
  EXPECT_TRUE(createModelResourcesCpu(std::move(*fine))) << "the sample itself is fine";
}

TEST(ModelResources, AnInconsistentHandBuiltAssetIsAnErrorOnGpuUpload) {
  OSSA_REQUIRE_GPU(gpu);
  for (const ModelAsset& asset : inconsistentSamples()) {
    auto up = createModelResources(*gpu, asset);
    ASSERT_FALSE(up) << "the upload should refuse it";
    EXPECT_EQ(up.error().message, createModelResourcesCpu(asset).error().message);
  }
}

TEST(ModelResources, ClipsFromAnotherFileBindByJointName) {
  auto a = test::importFile(test::sampleCharacter());
  ASSERT_TRUE(a) << a.error().str();
  auto lib = test::importFile(std::string(OSSA_SOURCE_DIR) + "/assets/character_polylist.dae");
  ASSERT_TRUE(lib) << lib.error().str();
  auto model = createModelResourcesCpu(std::move(*a));
  ASSERT_TRUE(model);
  // Rename the library's clips so they are told apart from the model's own.
  std::vector<ClipData> clips = lib->clips;
  for (ClipData& c : clips) c.name = "lib_" + c.name;
  auto merged = withClips(**model, clips);
  ASSERT_TRUE(merged) << merged.error().str();
  EXPECT_EQ((*merged)->clips.size(), 6u);
  ASSERT_TRUE((*merged)->findClip("lib_wave"));
  EXPECT_EQ((*merged)->clipIndex("lib_wave"), 5);
  EXPECT_EQ((*model)->clips.size(), 3u) << "withClips must not change the original";

  // The library's wave poses the model exactly like the model's own wave.
  World w1, w2;
  Entity e1 = spawnCharacter(w1, *merged, Trs{}, (*merged)->findClip("wave"));
  Entity e2 = spawnCharacter(w2, *merged, Trs{}, (*merged)->findClip("lib_wave"));
  w1.get<AnimationPlayer>(e1).time = 4.7f;
  w2.get<AnimationPlayer>(e2).time = 4.7f;
  updateScene(w1, 0.0f);
  updateScene(w2, 0.0f);
  const auto& m1 = w1.get<Skeleton>(e1).model;
  const auto& m2 = w2.get<Skeleton>(e2).model;
  ASSERT_EQ(m1.size(), m2.size());
  for (std::size_t i = 0; i < m1.size(); ++i)
    for (int c = 0; c < 4; ++c) EXPECT_LT(glm::length(m1[i][c] - m2[i][c]), 1e-5f) << "joint " << i;
}

TEST(ModelResources, ClipMatchingNoJointIsAnError) {
  auto model = sampleModel();
  ASSERT_TRUE(model) << model.error().str();
  ClipData c;
  c.name = "alien";
  c.end = 1.0f;
  JointTrack t;
  t.name = "tentacle_3";
  t.rotation.times = {0.0f, 1.0f};
  t.rotation.values = {quat(1, 0, 0, 0), quat(1, 0, 0, 0)};
  c.tracks.push_back(t);
  auto merged = withClips(**model, {c});
  ASSERT_FALSE(merged);
  EXPECT_EQ(merged.error().code, Errc::not_found);
  EXPECT_NE(merged.error().message.find("alien"), std::string::npos) << merged.error().message;
}

TEST(ModelResources, CharactersShareTheAssetButNotThePose) {
  auto model = sampleModel();
  ASSERT_TRUE(model) << model.error().str();
  World world;
  Entity x = spawnCharacter(world, *model, Trs{}, (*model)->findClip("walk"));
  Entity y = spawnCharacter(world, *model, Trs{}, (*model)->findClip("walk"));
  world.get<AnimationPlayer>(y).time += 0.5f;
  updateScene(world, 0.0f);
  EXPECT_EQ(world.get<Skeleton>(x).asset, world.get<Skeleton>(y).asset);
  EXPECT_NE(world.get<Skeleton>(x).model[10], world.get<Skeleton>(y).model[10]);
  Aabb b = posedBounds(world);
  EXPECT_FALSE(b.empty());
  EXPECT_NEAR(b.extent().y, 1.8f, 0.25f);
}

/// A unit sphere bound rigidly to a node that its rest pose moves up by `lift`: a model of one static mesh.
std::shared_ptr<const ModelResources> liftedSphere(float lift) {
  ModelAsset a;
  a.skeleton.names = {"prop"};
  a.skeleton.parents = {-1};
  Trs rest;
  rest.translation = vec3(0.0f, lift, 0.0f);
  a.skeleton.rest = {rest};
  a.skeleton.rest_matrix = {glm::translate(mat4(1.0f), rest.translation)};
  a.skeleton.is_joint = {false};
  a.meshes.push_back(test::uvSphere(16, 32));
  bindRigid(a.meshes[0], 0);
  a.materials.emplace_back();
  auto m = createModelResourcesCpu(std::move(a));
  EXPECT_TRUE(m) << m.error().str();
  return m ? *m : nullptr;
}

// The sample stands on the origin: its ground is y = 0.
TEST(GroundPlacement, ACharacterStandingOnTheOriginGetsTheGroundAtZero) {
  auto model = sampleModel();
  ASSERT_TRUE(model) << model.error().str();
  const Aabb rest = restPoseBounds(*model);
  ASSERT_FALSE(rest.empty());
  EXPECT_LE(std::abs(rest.min.y), kStandingTolerance * rest.extent().y) << "the sample's soles are at y = 0";
  const GroundPlacement g = placeGround(rest);
  EXPECT_TRUE(g.on_origin);
  EXPECT_EQ(g.height, 0.0f);
}

// A prop centred on the origin, or floating above it, gets the ground under its lowest point, not through it.
TEST(GroundPlacement, AModelNotStandingOnTheOriginGetsTheGroundUnderItsLowestPoint) {
  for (float lift : {0.0f, 0.5f, -3.0f}) {
    auto model = liftedSphere(lift);
    ASSERT_TRUE(model);
    const Aabb rest = restPoseBounds(model);
    EXPECT_NEAR(rest.min.y, lift - 1.0f, 1e-5f);
    const GroundPlacement g = placeGround(rest);
    EXPECT_FALSE(g.on_origin) << "lift " << lift;
    EXPECT_LT(g.height, rest.min.y) << "the plane is under every vertex";
    EXPECT_GT(g.height, rest.min.y - 0.002f * rest.extent().y) << "and just under, not far below";
  }
  // Standing on the origin (within the tolerance) is y = 0, even a little above or below.
  for (float lift : {1.0f, 1.02f, 0.98f}) EXPECT_TRUE(placeGround(restPoseBounds(liftedSphere(lift))).on_origin) << lift;
  EXPECT_FALSE(placeGround(restPoseBounds(liftedSphere(1.1f))).on_origin);
  EXPECT_TRUE(placeGround(Aabb{}).on_origin) << "nothing to stand on: y = 0";
}

}  // namespace
}  // namespace ossa
