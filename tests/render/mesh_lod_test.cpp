// Levels of detail without a GPU (mesh_lod.hpp): the chain buildMeshLod makes
// from the sample character, what it keeps (UV charts, skin partitions, every
// triangle of level 0), the vertex order, the skin margin and the level choice.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <set>

#include "ossa/render/culling.hpp"
#include "ossa/render/mesh_lod.hpp"
#include "support/model_fixture.hpp"

namespace ossa {
namespace {

const MeshData& sampleMesh() {
  static const ModelAsset asset = [] {
    auto a = test::importFile(test::sampleCharacter());
    EXPECT_TRUE(a.ok());
    return a ? std::move(*a) : ModelAsset{};
  }();
  return asset.meshes.at(0);
}

/// Union-find over vertices: the connected pieces of `indices` (each UV chart of a mesh
/// whose seams split vertices is one piece).
std::vector<std::uint32_t> pieces(const std::vector<std::uint32_t>& indices, std::size_t vertices) {
  std::vector<std::uint32_t> parent(vertices);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3)
    for (int k = 1; k < 3; ++k) parent[find(indices[t + std::size_t(k)])] = find(indices[t]);
  for (std::uint32_t v = 0; v < vertices; ++v) parent[v] = find(v);
  return parent;
}

/// Level `k`'s triangles in the MeshData's vertex numbering.
std::vector<std::uint32_t> levelIndices(const MeshLod& lod, int k) {
  const gpu::IndexRange r = lod.gpu.levels.at(std::size_t(k));
  std::vector<std::uint32_t> out(lod.gpu.indices.begin() + r.first, lod.gpu.indices.begin() + r.first + r.count);
  for (std::uint32_t& i : out) i = lod.gpu.vertex_order[i];
  return out;
}

TEST(MeshLod, TheSampleGetsAChainOfShrinkingLevelsWithGrowingErrors) {
  const MeshData& m = sampleMesh();
  const MeshLod lod = buildMeshLod(m);
  ASSERT_GE(lod.levels, 2);
  ASSERT_EQ(lod.gpu.levels.size(), std::size_t(lod.levels));
  EXPECT_EQ(lod.gpu.levels[0].count, m.indices.size());
  EXPECT_EQ(lod.error[0], 0.0f);
  for (int k = 1; k < lod.levels; ++k) {
    const auto prev = lod.gpu.levels[std::size_t(k - 1)].count, cur = lod.gpu.levels[std::size_t(k)].count;
    std::printf("level %d: %u triangles, error %.4f\n", k, cur / 3, double(lod.error[std::size_t(k)]));
    EXPECT_LE(float(cur), 0.85f * float(prev)) << "level " << k;
    EXPECT_EQ(cur % 3, 0u);
    EXPECT_GE(lod.error[std::size_t(k)], lod.error[std::size_t(k - 1)]);
  }
  EXPECT_GT(lod.error[std::size_t(lod.levels - 1)], 0.0f);
  EXPECT_LE(lod.gpu.levels.back().count, m.indices.size() / 6) << "the coarsest level keeps at most 1/6 of the triangles";
}

// Refinement (LodOptions::refine_rounds) locks the vertices farthest from a level and makes
// it again at the same target. On the sample, without poses, it must keep each seam-kept
// level's size (within 5 %), never raise its error, and lower levels 1-3's errors by 15 % or
// more in sum (2.8 + 9.5 + 22.4 -> 2.7 + 8.0 + 16.4 mm when written). Were the locks ignored
// by meshopt, every round would give the same level and nothing would be lower.
TEST(MeshLod, RefinementLowersTheErrorsOfLevelsOfTheSameSize) {
  const MeshData& m = sampleMesh();
  LodOptions plain;
  plain.refine_rounds = 0;
  const MeshLod before = buildMeshLod(m, plain), after = buildMeshLod(m);
  ASSERT_GE(std::min(before.first_welded, after.first_welded), 4);
  float sum_before = 0.0f, sum_after = 0.0f;
  for (int k = 1; k < 4; ++k) {
    const auto ks = std::size_t(k);
    const float a = float(before.gpu.levels[ks].count), b = float(after.gpu.levels[ks].count);
    std::printf("level %d: %.0f -> %.0f triangles, error %.4f -> %.4f\n", k, a / 3, b / 3, double(before.bind_error[ks]),
                double(after.bind_error[ks]));
    EXPECT_NEAR(b, a, 0.05f * a) << "level " << k;
    EXPECT_LE(after.bind_error[ks], before.bind_error[ks]) << "level " << k;
    sum_before += before.bind_error[ks];
    sum_after += after.bind_error[ks];
  }
  EXPECT_LE(sum_after, 0.85f * sum_before);
}

// Levels are measured on two threads once vertices x poses reach 2^20. 320 copies of one
// pose take the sample past that; their errors must equal those of the pose alone (measured
// on one thread), bit for bit: the threads change nothing, and a repeated pose neither.
TEST(MeshLod, LevelsMeasuredOnTwoThreadsGiveTheErrorsOfOne) {
  const MeshData& m = sampleMesh();
  std::vector<vec3> pose(m.positions.size());
  for (std::size_t i = 0; i < pose.size(); ++i) {
    const vec3 p = vec3(m.skin.bind_shape * vec4(m.positions[i], 1.0f));
    pose[i] = p + 0.03f * vec3(std::sin(4.0f * p.y), 0.0f, std::cos(3.0f * p.y));  // a twist along the height
  }
  LodOptions one, many;
  one.pose_sets = {{pose}};
  many.pose_sets = {std::vector<std::vector<vec3>>(320, pose)};
  ASSERT_GE(m.positions.size() * 321, std::size_t(1) << 20) << "the sample no longer takes the threaded path";
  const MeshLod a = buildMeshLod(m, one), b = buildMeshLod(m, many);
  ASSERT_GE(a.levels, 3);
  ASSERT_EQ(a.levels, b.levels);
  for (int k = 0; k < a.levels; ++k) {
    const auto ks = std::size_t(k);
    EXPECT_EQ(a.error[ks], b.error[ks]) << "level " << k;
    EXPECT_EQ(a.bind_error[ks], b.bind_error[ks]) << "level " << k;
    EXPECT_EQ(a.set_error.at(0)[ks], b.set_error.at(0)[ks]) << "level " << k;
  }
  bool costs_more = false;  // else the equalities above would hold with the poses ignored
  for (int k = 1; k < a.levels; ++k) costs_more |= a.set_error[0][std::size_t(k)] > a.bind_error[std::size_t(k)];
  EXPECT_TRUE(costs_more) << "the pose should cost more than the rest pose at some level";
  EXPECT_EQ(a.gpu.indices, b.gpu.indices);
}

TEST(MeshLod, LevelZeroHasEveryTriangleAndTheVertexOrderIsAPermutation) {
  const MeshData& m = sampleMesh();
  const MeshLod lod = buildMeshLod(m);
  std::vector<std::uint32_t> order = lod.gpu.vertex_order;
  ASSERT_EQ(order.size(), m.positions.size());
  std::sort(order.begin(), order.end());
  for (std::size_t i = 0; i < order.size(); ++i) ASSERT_EQ(order[i], i);
  // The same triangles (corners rotated to start at the smallest index) as the mesh, reordered.
  auto canonical = [](const std::vector<std::uint32_t>& idx) {
    std::multiset<std::array<std::uint32_t, 3>> tris;
    for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
      std::array<std::uint32_t, 3> a{idx[t], idx[t + 1], idx[t + 2]};
      std::rotate(a.begin(), std::min_element(a.begin(), a.end()), a.end());
      tris.insert(a);
    }
    return tris;
  };
  EXPECT_EQ(canonical(levelIndices(lod, 0)), canonical(m.indices));
  // The coarsest level's vertices come first in the GPU order.
  const gpu::IndexRange last = lod.gpu.levels.back();
  std::set<std::uint32_t> used(lod.gpu.indices.begin() + last.first, lod.gpu.indices.begin() + last.first + last.count);
  EXPECT_EQ(*used.rbegin(), used.size() - 1);
}

/// Asserts that no triangle of `lod`'s levels past 0 joins two UV charts of `m` (before its
/// welded levels) or two of its dominant-joint skin partitions (in every level).
void expectChartsAndPartitionsKept(const MeshData& m, const MeshLod& lod) {
  const std::vector<std::uint32_t> chart = pieces(m.indices, m.positions.size());
  // Vertices by position (the smallest index at each position): welded levels use one vertex
  // of a position for all of them.
  std::map<std::array<float, 3>, std::uint32_t> by_position;
  std::vector<std::uint32_t> weld(m.positions.size());
  for (std::uint32_t v = 0; v < weld.size(); ++v)
    weld[v] = by_position.try_emplace({m.positions[v].x, m.positions[v].y, m.positions[v].z}, v).first->second;
  // The vertices each dominant-joint partition of level 0 uses.
  std::vector<std::uint32_t> dom(m.positions.size());
  for (std::size_t i = 0; i < dom.size(); ++i)
    dom[i] = m.joints[i][std::size_t(std::max_element(&m.weights[i][0], &m.weights[i][0] + 4) - &m.weights[i][0])];
  std::map<std::uint32_t, std::set<std::uint32_t>> partition;
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const std::uint32_t a = dom[m.indices[t]], b = dom[m.indices[t + 1]], c = dom[m.indices[t + 2]];
    const std::uint32_t key = (b == c && a != b) ? b : a;
    for (int k = 0; k < 3; ++k) partition[key].insert(weld[m.indices[t + std::size_t(k)]]);
  }
  ASSERT_GT(partition.size(), 4u);
  std::set<std::uint32_t> charts(chart.begin(), chart.end());
  ASSERT_GT(charts.size(), 1u) << "the mesh has UV seams";
  for (int k = 1; k < lod.levels; ++k) {
    const std::vector<std::uint32_t> idx = levelIndices(lod, k);
    for (std::size_t t = 0; t < idx.size(); t += 3) {
      const std::uint32_t a = idx[t], b = idx[t + 1], c = idx[t + 2];
      if (k < lod.first_welded) {
        ASSERT_TRUE(chart[a] == chart[b] && chart[b] == chart[c]) << "level " << k << " triangle " << t / 3;
      }
      const bool in_one = std::any_of(partition.begin(), partition.end(), [&](const auto& p) {
        return p.second.count(weld[a]) && p.second.count(weld[b]) && p.second.count(weld[c]);
      });
      ASSERT_TRUE(in_one) << "level " << k << " triangle " << t / 3 << " crosses a skin boundary";
    }
  }
}

// On the sample every level keeps its seams (the UV poles welded, below, join no charts).
TEST(MeshLod, NoTriangleJoinsTwoSkinPartitionsNorTwoUvChartsBeforeTheWeldedLevels) {
  const MeshData& m = sampleMesh();
  const MeshLod lod = buildMeshLod(m);
  ASSERT_GE(lod.levels, 5);
  expectChartsAndPartitionsKept(m, lod);
}

/// The positions of `m` that three or more vertices share, all in one UV chart (UV poles), with their vertices.
std::vector<std::vector<std::uint32_t>> uvPoles(const MeshData& m) {
  const std::vector<std::uint32_t> chart = pieces(m.indices, m.positions.size());
  std::map<std::array<float, 3>, std::vector<std::uint32_t>> at;
  for (std::uint32_t v = 0; v < m.positions.size(); ++v) at[{m.positions[v].x, m.positions[v].y, m.positions[v].z}].push_back(v);
  std::vector<std::vector<std::uint32_t>> poles;
  for (auto& [p, vs] : at) {
    const bool one_chart = std::all_of(vs.begin(), vs.end(), [&](std::uint32_t v) { return chart[v] == chart[vs[0]]; });
    if (vs.size() >= 3 && one_chart) poles.push_back(vs);
  }
  return poles;
}

/// How many copies of `pole` level `k` of `lod` draws.
long copiesDrawn(const MeshLod& lod, int k, const std::vector<std::uint32_t>& pole) {
  const std::vector<std::uint32_t> idx = levelIndices(lod, k);
  const std::set<std::uint32_t> used(idx.begin(), idx.end());
  return std::count_if(pole.begin(), pole.end(), [&](std::uint32_t v) { return used.count(v) > 0; });
}

// The sample's capsules are mapped like UV spheres: at each of the 28 poles every triangle of
// the fan has its own copy of the apex (its own u). meshopt 0.18 locks a position of three or
// more vertices, and the fan's ring, whose edges to the copies are open, with it: that held
// every seam-kept level above 1110 triangles (20 %). The copies are welded for the simplifier,
// so a level draws at most one of them, and the seam-kept chain goes below 15 %.
TEST(MeshLod, UvPolesAreWeldedSoSeamKeptLevelsGoBelowASeventhOfTheTriangles) {
  const MeshData& m = sampleMesh();
  const std::vector<std::vector<std::uint32_t>> poles = uvPoles(m);
  ASSERT_EQ(poles.size(), 28u) << "two per capsule";
  LodOptions positional;  // the poles alone: skin-aware levels (tested in lod_build_test.cpp) stray further at rest
  positional.influence_step = 0.0f;
  positional.skin_bend = 0.0f;
  const MeshLod lod = buildMeshLod(m, positional);
  ASSERT_EQ(lod.first_welded, kMaxLodLevels) << "no level of the sample needs its seams welded";
  for (int k = 1; k < lod.levels; ++k)
    for (const auto& pole : poles) EXPECT_LE(copiesDrawn(lod, k, pole), 1) << "level " << k;
  const float last = float(lod.gpu.levels.back().count);
  EXPECT_LT(last, float(m.indices.size()) / 7.0f) << "the coarsest seam-kept level: " << last / 3 << " triangles";
  EXPECT_LT(lod.bind_error[std::size_t(lod.levels - 1)], 0.05f) << "and it stays within 5 cm at rest";
}

// Three or more vertices at one position in one chart are welded only as a pole: one normal,
// UVs on one line. The same copies with unrelated UVs (a branch of cuts inside a chart) or
// with two normals (a hard corner) stay split, so meshopt keeps them all.
TEST(MeshLod, OnlyPoleLikeCopiesAreWelded) {
  const std::vector<std::vector<std::uint32_t>> poles = uvPoles(sampleMesh());
  ASSERT_FALSE(poles.empty());
  const std::vector<std::uint32_t>& pole = poles.front();
  MeshData scattered = sampleMesh(), creased = sampleMesh();
  for (std::size_t i = 0; i < pole.size(); ++i) {
    scattered.uvs[pole[i]] = vec2(std::fmod(0.137f * float(i), 1.0f), std::fmod(0.291f * float(i * i), 1.0f));
    if (i % 2) creased.normals[pole[i]] = glm::normalize(creased.normals[pole[i]] + vec3(0.3f, 0.0f, 0.0f));
  }
  for (const MeshData* m : {&scattered, &creased}) {
    const MeshLod lod = buildMeshLod(*m);
    ASSERT_GE(lod.levels, 2);
    EXPECT_GE(copiesDrawn(lod, 1, pole), 2) << (m == &scattered ? "scattered UVs" : "two normals");
    EXPECT_LE(copiesDrawn(lod, 1, poles.back()), 1) << "another pole is still welded";
  }
}

/// `m` with every triangle its own UV chart: each corner its own vertex, as a faceted export
/// writes it (only what buildMeshLod reads: positions, skin and indices).
MeshData faceted(const MeshData& m) {
  MeshData f;
  f.skin = m.skin;
  for (std::uint32_t v : m.indices) {
    f.indices.push_back(std::uint32_t(f.positions.size()));
    f.positions.push_back(m.positions[v]);
    f.joints.push_back(m.joints[v]);
    f.weights.push_back(m.weights[v]);
  }
  return f;
}

// Every position of a faceted mesh is shared by vertices of several charts (a corner of each,
// never a pole), so the seams stop meshopt at once. The chain goes on with the seams welded:
// depth-only levels (the colour passes never draw them; see CrowdLod and SceneRenderer
// tests), which still keep the skin partitions.
TEST(MeshLod, AFacetedMeshGoesOnWithWeldedLevelsThatKeepTheSkinPartitions) {
  const MeshData f = faceted(sampleMesh());
  ASSERT_TRUE(uvPoles(f).empty());
  const MeshLod lod = buildMeshLod(f);
  ASSERT_LT(lod.first_welded, lod.levels) << "the seams should stop the simplifier";
  EXPECT_EQ(lod.first_welded, 1) << "level 1 on are welded: the colour passes draw level 0";
  std::printf("faceted: first welded %d of %d levels\n", lod.first_welded, lod.levels);
  EXPECT_LE(lod.gpu.levels.back().count, f.indices.size() / 6);
  expectChartsAndPartitionsKept(f, lod);
}

TEST(MeshLod, PosedVerticesStayWithinTheSkinMarginOfTheJoints) {
  auto asset = test::importFile(test::sampleCharacter());
  ASSERT_TRUE(asset.ok());
  auto model = createModelResourcesCpu(std::move(*asset));
  ASSERT_TRUE(model.ok());
  const ModelResources& res = **model;
  EXPECT_GT(res.lod.skin_margin, 0.0f);
  EXPECT_LT(res.lod.skin_margin, res.bind_bounds.radius());
  World world;
  Trs place;
  place.translation = vec3(3.0f, 0.0f, -2.0f);
  place.scale = vec3(2.0f);
  const Entity root = spawnCharacter(world, *model, place, res.clips.empty() ? nullptr : res.clips.front());
  for (int frame = 0; frame < 12; ++frame) {
    updateScene(world, frame == 0 ? 0.0f : 0.13f);
    const Sphere s = characterBounds(world.get<Skeleton>(root), world.get<Transform>(root).world,
                                     world.get<CharacterLod>(root).skin_margin);
    float farthest = 0.0f;
    for (auto [e, mesh] : world.view<const SkinnedMesh>()) {
      const std::vector<vec3> pos = test::cpuSkin(*mesh.data, mesh.palette);
      for (const vec3& v : pos)
        farthest = std::max(farthest, glm::length(vec3(world.get<Transform>(root).world * vec4(v, 1.0f)) - s.center));
    }
    EXPECT_LE(farthest, s.radius) << "frame " << frame;
    EXPECT_GT(farthest, 0.5f * s.radius) << "frame " << frame << ": the bounds should be tight-ish";
  }
}

TEST(MeshLod, ChooseLevelTakesTheCoarsestWithinThePixelErrorWithHysteresis) {
  const std::array<float, 4> px{0.0f, 0.5f, 1.0f, 4.0f};  // error of each level in pixels
  // From full detail: a level is taken once it is below 1 px x (1 - 0.25).
  EXPECT_EQ(chooseLodLevel(px, 0, 1.0f, 0.25f), 1);
  EXPECT_EQ(chooseLodLevel(px, 0, 2.0f, 0.25f), 2);
  EXPECT_EQ(chooseLodLevel(px, 0, 8.0f, 0.25f), 3);
  EXPECT_EQ(chooseLodLevel(px, 0, 0.1f, 0.25f), 0);
  // At level 2 (1 px): kept while below 1.25 px, left for a finer one above.
  EXPECT_EQ(chooseLodLevel(px, 2, 0.9f, 0.25f), 2);
  EXPECT_EQ(chooseLodLevel(px, 2, 0.7f, 0.25f), 1);
  // Level 3 (4 px) is taken once 4 px <= 0.75 x the limit, and kept until 4 px > 1.25 x the limit.
  EXPECT_EQ(chooseLodLevel(px, 2, 5.0f, 0.25f), 2);
  EXPECT_EQ(chooseLodLevel(px, 2, 5.4f, 0.25f), 3);
  EXPECT_EQ(chooseLodLevel(px, 3, 3.3f, 0.25f), 3);
  EXPECT_EQ(chooseLodLevel(px, 3, 3.1f, 0.25f), 2);
  // No hysteresis: the plain coarsest level within the limit.
  EXPECT_EQ(chooseLodLevel(px, 0, 1.0f, 0.0f), 2);
  EXPECT_EQ(chooseLodLevel(std::span<const float>(px.data(), 1), 0, 100.0f, 0.25f), 0);
}

TEST(MeshLod, AMeshWithoutASkinHasAMarginFromItsNode) {
  MeshData m;
  m.positions = {vec3(1, 0, 0), vec3(0, 2, 0), vec3(0, 0, -3)};
  m.indices = {0, 1, 2};
  m.skin.rigid = true;
  m.skin.joints = {0};
  m.skin.inverse_bind = {mat4(1.0f)};
  EXPECT_FLOAT_EQ(skinMargin(m), 3.0f);
  const MeshLod lod = buildMeshLod(m);
  EXPECT_EQ(lod.levels, 1);
  EXPECT_EQ(lod.gpu.levels.at(0).count, 3u);
}

}  // namespace
}  // namespace ossa
