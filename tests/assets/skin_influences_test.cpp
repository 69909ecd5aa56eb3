#include "ossa/assets/skin_influences.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <random>

namespace ossa {
namespace {

PackedInfluences pack(std::vector<RawInfluence> in, bool* dropped = nullptr) {
  std::vector<RawInfluence> scratch;
  return packInfluences(in, scratch, dropped);
}

float sum(const PackedInfluences& p) { return p.weights.x + p.weights.y + p.weights.z + p.weights.w; }

/// The rule as the docs say it, with the standard library: the reference that
/// packInfluences' in-place fast path (8 pairs or fewer) and its vector path must equal.
PackedInfluences referencePack(std::vector<RawInfluence> in, bool& dropped) {
  std::vector<RawInfluence> v;
  for (const RawInfluence& r : in)
    if (r.joint >= 0 && r.joint <= 65535 && r.weight > 0.0f && std::isfinite(r.weight)) v.push_back(r);
  std::stable_sort(v.begin(), v.end(), [](const RawInfluence& a, const RawInfluence& b) { return a.joint < b.joint; });
  std::vector<RawInfluence> merged;
  for (const RawInfluence& r : v) {
    if (!merged.empty() && merged.back().joint == r.joint) merged.back().weight += r.weight;
    else merged.push_back(r);
  }
  std::stable_sort(merged.begin(), merged.end(), [](const RawInfluence& a, const RawInfluence& b) { return a.weight > b.weight; });
  dropped = merged.size() > std::size_t(kMaxInfluences);
  if (dropped) merged.resize(kMaxInfluences);
  float sum = 0.0f;
  for (const RawInfluence& r : merged) sum += r.weight;
  PackedInfluences out;
  if (merged.empty() || !(sum > 0.0f)) return out;
  out.count = static_cast<int>(merged.size());
  for (std::size_t k = 0; k < merged.size(); ++k) {
    out.joints[static_cast<int>(k)] = static_cast<std::uint16_t>(merged[k].joint);
    out.weights[static_cast<int>(k)] = merged[k].weight / sum;
  }
  return out;
}

/// Same count, and in every slot the same joint and the same weight bits.
::testing::AssertionResult samePacking(const PackedInfluences& got, const PackedInfluences& want) {
  if (got.count != want.count) return ::testing::AssertionFailure() << "count " << got.count << " != " << want.count;
  for (int k = 0; k < 4; ++k) {
    if (got.joints[k] != want.joints[k]) return ::testing::AssertionFailure() << "slot " << k << " joint " << got.joints[k] << " != " << want.joints[k];
    if (std::bit_cast<std::uint32_t>(got.weights[k]) != std::bit_cast<std::uint32_t>(want.weights[k]))
      return ::testing::AssertionFailure() << "slot " << k << " weight " << got.weights[k] << " != " << want.weights[k];
  }
  return ::testing::AssertionSuccess();
}

TEST(SkinInfluences, EveryInputSizeMatchesTheReferenceRuleBitForBit) {
  std::mt19937 rng(11);
  std::vector<RawInfluence> scratch;
  for (int trial = 0; trial < 4000; ++trial) {
    const int n = trial % 41;  // 0..8 on the stack, 9..40 through the vector, above 16 std::stable_sort
    std::vector<RawInfluence> in;
    for (int i = 0; i < n; ++i) {
      const int joint = static_cast<int>(rng() % 12) - 1;  // repeats, and -1 (unusable)
      const float w = (rng() % 7 == 0) ? 0.0f : static_cast<float>(rng() % 5 + 1) * 0.125f;  // ties on purpose
      in.push_back({joint, w});
    }
    bool want_dropped = false, got_dropped = false;
    const PackedInfluences want = referencePack(in, want_dropped);
    const PackedInfluences got = packInfluences(in, scratch, &got_dropped);
    ASSERT_EQ(got.count, want.count) << "trial " << trial;
    ASSERT_EQ(got_dropped, want_dropped) << "trial " << trial;
    for (int k = 0; k < want.count; ++k) {
      ASSERT_EQ(got.joints[k], want.joints[k]) << "trial " << trial << " slot " << k;
      ASSERT_EQ(std::bit_cast<std::uint32_t>(got.weights[k]), std::bit_cast<std::uint32_t>(want.weights[k])) << "trial " << trial;
    }
  }
}

TEST(SkinInfluences, FourOrFewerDistinctJointsTakeTheSortingNetworkAndMatchTheRule) {
  // The fast path (at most 4 usable pairs on distinct joints): every order of input,
  // equal weights (the lower joint must come first), tiny and huge weights, joints up
  // to 65535, zero and unusable pairs mixed in (filtered before the path is chosen).
  std::mt19937 rng(29);
  std::vector<RawInfluence> scratch;
  for (int trial = 0; trial < 20000; ++trial) {
    const int n = 1 + trial % 6;
    std::vector<RawInfluence> in;
    std::vector<int> used;
    for (int i = 0; i < n; ++i) {
      int joint = static_cast<int>(rng() % (trial % 3 == 0 ? 65536u : 9u));
      if (trial % 5 != 0)  // mostly distinct joints, sometimes repeats (the general path)
        while (std::find(used.begin(), used.end(), joint) != used.end()) joint = (joint + 1) % 65536;
      used.push_back(joint);
      float w;
      switch (rng() % 6) {
        case 0: w = 0.25f; break;  // ties
        case 1: w = 0.0f; break;   // unusable
        case 2: w = std::ldexp(1.0f, -static_cast<int>(rng() % 120)); break;
        default: w = static_cast<float>(rng() % 1000000) / 999999.0f;
      }
      in.push_back({joint, w});
    }
    bool want_dropped = false, got_dropped = true;
    const PackedInfluences want = referencePack(in, want_dropped);
    const PackedInfluences got = packInfluences(in, scratch, &got_dropped);
    ASSERT_TRUE(samePacking(got, want)) << "trial " << trial;
    ASSERT_EQ(got_dropped, want_dropped) << "trial " << trial;
  }
}

TEST(SkinInfluences, PackSkinGivesEachVertexWhatPackInfluencesGives) {
  // packSkin takes the four-pair path in place; every vertex must come out as
  // packInfluences alone packs it, and the over-limit and unweighted counts match.
  std::mt19937 rng(41);
  RawInfluences raw;
  std::vector<std::vector<RawInfluence>> vertices;
  for (int v = 0; v < 5000; ++v) {
    std::vector<RawInfluence> pairs(v % 9);  // 0..8 pairs: both paths, and more than 4
    for (RawInfluence& r : pairs) r = {static_cast<int>(rng() % 7) - 1, (rng() % 4 == 0) ? 0.0f : static_cast<float>(rng() % 9) / 8.0f};
    raw.addVertex(pairs);
    vertices.push_back(pairs);
  }
  const PackedSkin packed = packSkin(raw);
  ASSERT_EQ(packed.vertices.size(), vertices.size());
  std::vector<RawInfluence> scratch;
  std::size_t over = 0, unweighted = 0;
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    bool dropped = false;
    const PackedInfluences want = packInfluences(vertices[v], scratch, &dropped);
    over += dropped ? 1 : 0;
    unweighted += want.count == 0 ? 1 : 0;
    const PackedInfluences& got = packed.vertices[v];
    ASSERT_TRUE(samePacking(got, want)) << "vertex " << v;
  }
  EXPECT_EQ(packed.over_limit, over);
  EXPECT_EQ(packed.unweighted, unweighted);
  EXPECT_GT(over, 0u);
  EXPECT_GT(unweighted, 0u);
}

TEST(SkinInfluences, PackSkinSetsMatchesPackSkinOfTheSamePairs) {
  // One set (the four-pair path) and two sets (eight pairs, some dropped), joints
  // past 65535 and zero weights included: the same packing as packSkin of the pairs.
  std::mt19937 rng(43);
  for (std::size_t nsets : {1u, 2u}) {
    const std::size_t count = 20003;  // not a multiple of 4: the vertices after the last group of four too
    std::vector<std::vector<std::uint32_t>> joints(nsets, std::vector<std::uint32_t>(count * 4));
    std::vector<std::vector<float>> weights(nsets, std::vector<float>(count * 4));
    const float odd[] = {0.0f, -0.0f, -0.5f, 0.25f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                         3e38f, 1e-40f /* subnormal */, std::numeric_limits<float>::min()};
    for (std::size_t s = 0; s < nsets; ++s)
      for (std::size_t i = 0; i < count * 4; ++i) {
        joints[s][i] = rng() % 50 == 0 ? 65535u + rng() % 3 : rng() % 24;  // 65535 is usable, 65536 is not
        weights[s][i] = rng() % 4 == 0 ? odd[rng() % 9] : static_cast<float>(rng() % 1000000) / 999983.0f;
      }
    RawInfluences raw;
    std::vector<InfluenceSet> sets;
    for (std::size_t s = 0; s < nsets; ++s) sets.push_back({joints[s], weights[s]});
    for (std::size_t v = 0; v < count; ++v) {
      std::vector<RawInfluence> pairs;
      for (std::size_t s = 0; s < nsets; ++s)
        for (std::size_t k = 0; k < 4; ++k) pairs.push_back({static_cast<std::int32_t>(joints[s][v * 4 + k]), weights[s][v * 4 + k]});
      raw.addVertex(pairs);
    }
    const PackedSkin want = packSkin(raw), got = packSkinSets(sets, count);
    ASSERT_EQ(got.vertices.size(), count);
    EXPECT_EQ(got.over_limit, want.over_limit);
    EXPECT_EQ(got.unweighted, want.unweighted);
    for (std::size_t v = 0; v < count; ++v) {
      ASSERT_TRUE(samePacking(got.vertices[v], want.vertices[v])) << "vertex " << v;
    }
    if (nsets == 2) {
      EXPECT_GT(got.over_limit, 0u);
    }
  }
}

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
