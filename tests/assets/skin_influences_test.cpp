#include "ossa/assets/skin_influences.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace ossa {
namespace {

PackedInfluences pack(std::vector<RawInfluence> in, bool* dropped = nullptr) {
  std::vector<RawInfluence> scratch;
  return packInfluences(in, scratch, dropped);
}

float sum(const PackedInfluences& p) { return p.weights.x + p.weights.y + p.weights.z + p.weights.w; }

TEST(SkinInfluences, KeepsTheFourLargestOfSixAndRenormalises) {
  bool dropped = false;
  PackedInfluences p = pack({{0, 0.05f}, {1, 0.3f}, {2, 0.1f}, {3, 0.25f}, {4, 0.2f}, {5, 0.1f}}, &dropped);
  EXPECT_TRUE(dropped);
  ASSERT_EQ(p.count, 4);
  // Largest first; of the two 0.1s the lower joint (2) is kept.
  EXPECT_EQ(p.joints, u16vec4(1, 3, 4, 2));
  const float kept = 0.3f + 0.25f + 0.2f + 0.1f;
  EXPECT_NEAR(p.weights.x, 0.3f / kept, 1e-6f);
  EXPECT_NEAR(p.weights.w, 0.1f / kept, 1e-6f);
  EXPECT_NEAR(sum(p), 1.0f, 1e-6f);
}

TEST(SkinInfluences, MergesRepeatedJointsBeforeChoosing) {
  // Joint 7 twice (0.15 + 0.15) beats joint 2 (0.2); five pairs, four joints: nothing dropped.
  bool dropped = true;
  PackedInfluences p = pack({{7, 0.15f}, {2, 0.2f}, {1, 0.4f}, {7, 0.15f}, {3, 0.1f}}, &dropped);
  EXPECT_FALSE(dropped);
  ASSERT_EQ(p.count, 4);
  EXPECT_EQ(p.joints, u16vec4(1, 7, 2, 3));
  EXPECT_NEAR(p.weights.y, 0.3f, 1e-6f);
  EXPECT_NEAR(sum(p), 1.0f, 1e-6f);
}

TEST(SkinInfluences, IgnoresZeroNegativeNanAndBindShapePairs) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  PackedInfluences p = pack({{0, 0.0f}, {1, -0.5f}, {2, nan}, {-1, 0.7f}, {3, 2.0f}, {70000, 1.0f}});
  ASSERT_EQ(p.count, 1);
  EXPECT_EQ(p.joints.x, 3);
  EXPECT_FLOAT_EQ(p.weights.x, 1.0f);
  EXPECT_EQ(p.weights.y, 0.0f);
}

TEST(SkinInfluences, NothingUsableGivesCountZero) {
  EXPECT_EQ(pack({}).count, 0);
  EXPECT_EQ(pack({{0, 0.0f}, {1, 0.0f}}).count, 0);
  EXPECT_EQ(pack({{0, std::numeric_limits<float>::quiet_NaN()}}).count, 0);
  // Each weight finite, the sum not: no division by infinity.
  const float big = std::numeric_limits<float>::max();
  EXPECT_EQ(pack({{0, big}, {1, big}}).count, 0);
}

TEST(SkinInfluences, PackSkinCountsOverLimitAndUnweightedOncePerMesh) {
  RawInfluences raw;
  raw.addVertex(std::vector<RawInfluence>{{0, 1}, {1, 1}, {2, 1}, {3, 1}, {4, 1}});
  raw.addVertex(std::vector<RawInfluence>{});
  raw.addVertex(std::vector<RawInfluence>{{0, 1}, {1, 1}, {2, 1}, {3, 1}, {4, 1}, {5, 1}});
  raw.addVertex(std::vector<RawInfluence>{{2, 0.5f}});
  ASSERT_EQ(raw.vertexCount(), 4u);
  PackedSkin packed = packSkin(raw);
  EXPECT_EQ(packed.over_limit, 2u);
  EXPECT_EQ(packed.unweighted, 1u);
  EXPECT_EQ(influenceWarning("mesh 'm'", packed),
            "mesh 'm': 2 vertices have more than 4 influences; the 4 largest are kept and renormalised");
  EXPECT_EQ(influenceWarning("mesh 'm'", packSkin(RawInfluences{})), "");

  MeshData m;
  m.positions.assign(5, vec3(0.0f));
  m.source_index = {0, 1, 2, 3, 1};
  applySkin(m, packed, 9);
  EXPECT_EQ(m.max_influences, 4);
  EXPECT_EQ(m.joints[1], u16vec4(9, 0, 0, 0)) << "the unweighted vertex falls back on the given joint";
  EXPECT_EQ(m.weights[1], vec4(1, 0, 0, 0));
  EXPECT_EQ(m.joints[4], m.joints[1]);
  EXPECT_EQ(m.joints[3], u16vec4(2, 0, 0, 0));
  EXPECT_NEAR(sum(PackedInfluences{m.joints[0], m.weights[0], 4}), 1.0f, 1e-6f);
}

TEST(SkinInfluences, ApplySkinWithExplicitIndices) {
  RawInfluences raw;
  raw.addVertex(std::vector<RawInfluence>{{1, 1}});
  raw.addVertex(std::vector<RawInfluence>{{2, 1}, {3, 1}});
  PackedSkin packed = packSkin(raw);
  MeshData m;
  m.positions.assign(2, vec3(0.0f));
  const std::vector<std::uint32_t> index = {1, 0};
  applySkin(m, packed, index, 0);
  EXPECT_EQ(m.joints[0], u16vec4(2, 3, 0, 0));
  EXPECT_EQ(m.joints[1], u16vec4(1, 0, 0, 0));
  EXPECT_EQ(m.max_influences, 2);
}

TEST(SkinInfluences, BindRigidGivesOneJointOnTheNode) {
  MeshData m;
  m.positions.assign(3, vec3(1.0f));
  m.skin.joints = {4, 5};
  bindRigid(m, 7);
  EXPECT_TRUE(m.skin.rigid);
  EXPECT_EQ(m.skin.joints, std::vector<std::int32_t>{7});
  ASSERT_EQ(m.skin.inverse_bind.size(), 1u);
  EXPECT_EQ(m.skin.inverse_bind[0], mat4(1.0f));
  ASSERT_EQ(m.weights.size(), 3u);
  EXPECT_EQ(m.weights[2], vec4(1, 0, 0, 0));
  EXPECT_EQ(m.joints[2], u16vec4(0));
  EXPECT_EQ(m.max_influences, 1);
  MeshData empty;
  bindRigid(empty, 0);
  EXPECT_EQ(empty.max_influences, 0);
}

}  // namespace
}  // namespace ossa
