// glTF animations that name the same accessors share their decoded keys, and
// bindClips binds each distinct set of keys once; every clip still plays as
// if it had been imported alone.
#include <gtest/gtest.h>

#include <bit>

#include "gltf_builder.hpp"
#include "ossa/anim/clip.hpp"
#include "ossa/anim/sampling_job.hpp"

namespace ossa::test {
namespace {

/// A root with a child, and `clips` animations keyed 0..1 s over 9 keys: the root's
/// translation and both nodes' rotations (one input accessor for all three samplers).
/// With `share_accessors` every animation names the same accessors (as
/// scripts/bench_load.py writes its 32-clip copies); else each has its own, equal values.
GltfBuilder twoBones(int clips, bool share_accessors) {
  GltfBuilder b;
  b.doc["nodes"] = json::array({{{"name", "root"}, {"children", {1}}}, {{"name", "tip"}, {"translation", {0, 1, 0}}}});
  b.doc["scenes"] = json::array({{{"nodes", {0}}}});
  std::vector<float> times, moves, turns, bends;
  for (int k = 0; k < 9; ++k) {
    const float t = static_cast<float>(k) / 8.0f;
    times.push_back(t);
    moves.insert(moves.end(), {t, 0.5f * t * t, -t});
    const float a = 0.7f * t, c = 1.3f * t * t;
    turns.insert(turns.end(), {0.0f, std::sin(a), 0.0f, std::cos(a)});
    bends.insert(bends.end(), {std::sin(c), 0.0f, 0.0f, std::cos(c)});
  }
  int in = -1, t = -1, r = -1, s = -1;
  for (int a = 0; a < clips; ++a) {
    if (a == 0 || !share_accessors)
      in = b.floats(times, "SCALAR"), t = b.floats(moves, "VEC3"), r = b.floats(turns, "VEC4"), s = b.floats(bends, "VEC4");
    b.doc["animations"].push_back(
        {{"name", "clip" + std::to_string(a)},
         {"samplers", json::array({{{"input", in}, {"output", t}}, {{"input", in}, {"output", r}}, {{"input", in}, {"output", s}}})},
         {"channels", json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}},
                                   {{"sampler", 1}, {"target", {{"node", 0}, {"path", "rotation"}}}},
                                   {{"sampler", 2}, {"target", {{"node", 1}, {"path", "rotation"}}}}})}});
  }
  return b;
}

/// The pose of `clip` at `time` over `skeleton`'s rest pose.
std::vector<Trs> poseAt(const AnimationClip& clip, const SkeletonData& skeleton, float time) {
  std::vector<Trs> out(skeleton.size());
  anim::SamplingJob job;
  job.clip = &clip;
  job.time = time;
  job.rest = skeleton.rest;
  job.output = out;
  EXPECT_TRUE(job.run());
  return out;
}

/// Every float of `a` and `b` has the same bits.
void expectSameBits(const std::vector<Trs>& a, const std::vector<Trs>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t j = 0; j < a.size(); ++j) {
    const float fa[10] = {a[j].translation.x, a[j].translation.y, a[j].translation.z, a[j].rotation.x, a[j].rotation.y,
                          a[j].rotation.z, a[j].rotation.w, a[j].scale.x, a[j].scale.y, a[j].scale.z};
    const float fb[10] = {b[j].translation.x, b[j].translation.y, b[j].translation.z, b[j].rotation.x, b[j].rotation.y,
                          b[j].rotation.z, b[j].rotation.w, b[j].scale.x, b[j].scale.y, b[j].scale.z};
    for (int c = 0; c < 10; ++c)
      ASSERT_EQ(std::bit_cast<std::uint32_t>(fa[c]), std::bit_cast<std::uint32_t>(fb[c])) << what << ", joint " << j << " component " << c;
  }
}

/// Each bound clip of `many` poses the skeleton as the one clip of `one` does, bit for bit,
/// at key times, between keys and outside the span.
void expectPlaysAsAlone(const ModelAsset& many, const std::vector<std::shared_ptr<const AnimationClip>>& bound,
                        const ModelAsset& one) {
  auto alone = bindClips(one.clips, one.skeleton);
  ASSERT_TRUE(alone.ok()) << alone.error().str();
  for (std::size_t c = 0; c < bound.size(); ++c)
    for (float t : {-0.5f, 0.0f, 0.0625f, 0.3f, 0.5f, 0.77f, 1.0f, 2.0f})
      expectSameBits(poseAt(*bound[c], many.skeleton, t), poseAt(*(*alone)[0], one.skeleton, t),
                     "clip " + std::to_string(c) + " at " + std::to_string(t));
}

TEST(GltfSharedClips, AnimationsNamingTheSameAccessorsShareTheirKeysAndBindOnce) {
  auto many = importGltf(twoBones(4, true).writeEmbedded("many.gltf"));
  ASSERT_TRUE(many) << errorOf(many);
  auto one = importGltf(twoBones(1, true).writeEmbedded("one.gltf"));
  ASSERT_TRUE(one) << errorOf(one);
  ASSERT_EQ(many->clips.size(), 4u);
  const ClipData& first = many->clips[0];
  ASSERT_EQ(first.tracks.size(), 2u);
  // One input accessor: the three tracks of a clip share one times buffer.
  EXPECT_TRUE(first.tracks[0].translation.times.sameBuffer(first.tracks[0].rotation.times));
  EXPECT_TRUE(first.tracks[0].rotation.times.sameBuffer(first.tracks[1].rotation.times));
  for (std::size_t c = 1; c < many->clips.size(); ++c) {
    const ClipData& clip = many->clips[c];
    EXPECT_EQ(clip.name, "clip" + std::to_string(c));
    EXPECT_TRUE(sameKeys(first, clip)) << c;
    EXPECT_TRUE(clip.tracks[0].translation.values.sameBuffer(first.tracks[0].translation.values)) << c;
    EXPECT_TRUE(clip.tracks[1].rotation.values.sameBuffer(first.tracks[1].rotation.values)) << c;
  }
  auto bound = bindClips(many->clips, many->skeleton);
  ASSERT_TRUE(bound.ok()) << bound.error().str();
  ASSERT_EQ(bound->size(), 4u);
  for (std::size_t c = 0; c < bound->size(); ++c) {
    EXPECT_EQ((*bound)[c]->name(), "clip" + std::to_string(c));
    EXPECT_TRUE((*bound)[c]->sharesKeys(*(*bound)[0])) << c;
    EXPECT_TRUE((*bound)[c]->playsLike(*(*bound)[0])) << c;
  }
  expectPlaysAsAlone(*many, *bound, *one);
}

TEST(GltfSharedClips, AnimationsWithTheirOwnAccessorsShareNothingAndPlayAlike) {
  auto many = importGltf(twoBones(3, false).writeEmbedded("many.gltf"));
  ASSERT_TRUE(many) << errorOf(many);
  auto one = importGltf(twoBones(1, false).writeEmbedded("one.gltf"));
  ASSERT_TRUE(one) << errorOf(one);
  ASSERT_EQ(many->clips.size(), 3u);
  const ClipData& first = many->clips[0];
  for (std::size_t c = 1; c < many->clips.size(); ++c) {
    const ClipData& clip = many->clips[c];
    EXPECT_FALSE(sameKeys(first, clip)) << c;
    EXPECT_FALSE(clip.tracks[0].translation.values.sameBuffer(first.tracks[0].translation.values)) << c;
    EXPECT_FALSE(clip.tracks[0].rotation.times.sameBuffer(first.tracks[0].rotation.times)) << c;
    EXPECT_EQ(clip.tracks[0].translation.values, first.tracks[0].translation.values) << c;  // equal values, apart
  }
  auto bound = bindClips(many->clips, many->skeleton);
  ASSERT_TRUE(bound.ok()) << bound.error().str();
  for (std::size_t c = 1; c < bound->size(); ++c) EXPECT_FALSE((*bound)[c]->sharesKeys(*(*bound)[0])) << c;
  expectPlaysAsAlone(*many, *bound, *one);
}

TEST(GltfSharedClips, ADanglingOrShortAccessorAfterASharedOneIsStillTheError) {
  GltfBuilder dangling = twoBones(3, true);
  dangling.doc["animations"][2]["samplers"][1]["output"] = 99;
  const std::string e = errorOf(importGltf(dangling.writeEmbedded()));
  EXPECT_NE(e.find("/animations/2/samplers/1/output: accessor 99 does not exist"), std::string::npos) << e;

  // The input is decoded already (animations 0 and 1); the short output is new, and refused.
  GltfBuilder short_output = twoBones(3, true);
  short_output.doc["animations"][2]["samplers"][0]["output"] = short_output.floats({1, 2, 3}, "VEC3");
  const std::string s = errorOf(importGltf(short_output.writeEmbedded()));
  EXPECT_NE(s.find("/animations/2/samplers/0/output: has 3 values for 9 keys"), std::string::npos) << s;
}

TEST(GltfSharedClips, SharedKeysCountAgainstMaxKeysAtEveryUse) {
  // 3 clips x 3 samplers x 9 keys = 81 keys, as checkImportLimits counts them.
  ImportOptions o;
  o.limits.max_keys = 80;
  const std::string e = errorOf(importGltf(twoBones(3, true).writeEmbedded(), o));
  EXPECT_NE(e.find("max_keys"), std::string::npos) << e;
  o.limits.max_keys = 81;
  auto r = importGltf(twoBones(3, true).writeEmbedded(), o);
  EXPECT_TRUE(r) << errorOf(r);
}

}  // namespace
}  // namespace ossa::test
