// The distance of a mesh's vertices from a level's surface (engine/src/render/lod_error.hpp),
// pose after pose: LevelDistance keeps each vertex's nearest triangle from one pose to seed
// the next, and stops once no vertex left can raise the largest distance. Both only prune:
// every answer must equal a brute-force search over all triangles, however far the poses jump.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "render/lod_error.hpp"

namespace ossa::lod {
namespace {

/// Distance from p to segment ab.
float segmentDistance(vec3 p, vec3 a, vec3 b) {
  const vec3 ab = b - a;
  const float len2 = glm::dot(ab, ab);
  const float t = len2 > 0.0f ? std::clamp(glm::dot(p - a, ab) / len2, 0.0f, 1.0f) : 0.0f;
  return glm::length(p - (a + t * ab));
}

/// Distance from p to triangle abc: to its plane where p projects inside, else to its nearest edge.
float triangleDistance(vec3 p, vec3 a, vec3 b, vec3 c) {
  const vec3 n = glm::cross(b - a, c - a);
  const float edges = std::min({segmentDistance(p, a, b), segmentDistance(p, b, c), segmentDistance(p, c, a)});
  if (glm::dot(n, n) <= 0.0f) return edges;
  const vec3 q = p - glm::dot(p - a, n) / glm::dot(n, n) * n;
  const bool inside = glm::dot(glm::cross(b - a, q - a), n) >= 0.0f && glm::dot(glm::cross(c - b, q - b), n) >= 0.0f &&
                      glm::dot(glm::cross(a - c, q - c), n) >= 0.0f;
  return inside ? std::min(edges, glm::length(p - q)) : edges;
}

/// A tube of `rings` x `segments` vertices along y; region per triangle: its ring band's third.
struct Tube {
  std::vector<vec3> positions;
  std::vector<std::uint32_t> indices, tri_region;
  VertexRegions regions;
};

Tube makeTube(int rings, int segments) {
  Tube t;
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const float a = 6.2831853f * float(s) / float(segments);
      t.positions.emplace_back(0.1f * std::cos(a), 0.05f * float(r), 0.1f * std::sin(a));
    }
  auto id = [&](int r, int s) { return static_cast<std::uint32_t>(r * segments + (s % segments)); };
  for (int r = 0; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const std::uint32_t region = static_cast<std::uint32_t>(3 * r / (rings - 1));
      for (std::uint32_t v : {id(r, s), id(r + 1, s), id(r + 1, s + 1), id(r, s), id(r + 1, s + 1), id(r, s + 1)})
        t.indices.push_back(v);
      t.tri_region.insert(t.tri_region.end(), {region, region});
    }
  std::vector<std::vector<std::uint32_t>> per(t.positions.size());
  for (std::size_t k = 0; k < t.indices.size(); ++k) per[t.indices[k]].push_back(t.tri_region[k / 3]);
  t.regions.first.push_back(0);
  for (auto& p : per) {
    std::sort(p.begin(), p.end());
    p.erase(std::unique(p.begin(), p.end()), p.end());
    t.regions.regions.insert(t.regions.regions.end(), p.begin(), p.end());
    t.regions.first.push_back(static_cast<std::uint32_t>(t.regions.regions.size()));
  }
  return t;
}

/// Per vertex, its distance from the level, brute force over every triangle of its regions
/// (of any region where none of its regions is left).
std::vector<float> bruteForceEach(const Tube& t, std::span<const vec3> pos, const std::vector<std::uint32_t>& level,
                                  const std::vector<std::uint32_t>& level_region) {
  std::vector<float> out(pos.size(), 0.0f);
  for (std::uint32_t v = 0; v < pos.size(); ++v) {
    const auto mine = std::span(t.regions.regions).subspan(t.regions.first[v], t.regions.first[v + 1] - t.regions.first[v]);
    auto own = [&](std::size_t tri) { return std::find(mine.begin(), mine.end(), level_region[tri]) != mine.end(); };
    bool any_own = false;
    for (std::size_t tri = 0; tri < level_region.size(); ++tri) any_own = any_own || own(tri);
    float best = std::numeric_limits<float>::max();
    for (std::size_t tri = 0; tri < level_region.size(); ++tri)
      if (!any_own || own(tri))
        best = std::min(best, triangleDistance(pos[v], pos[level[3 * tri]], pos[level[3 * tri + 1]], pos[level[3 * tri + 2]]));
    out[v] = best;
  }
  return out;
}

/// The largest of bruteForceEach.
float bruteForce(const Tube& t, std::span<const vec3> pos, const std::vector<std::uint32_t>& level,
                 const std::vector<std::uint32_t>& level_region) {
  const std::vector<float> each = bruteForceEach(t, pos, level, level_region);
  return *std::max_element(each.begin(), each.end());
}

/// A level of the tube: two of every three triangles, and none of the middle region's on one
/// side, so some vertices keep no triangle of their own region.
struct TubeLevel {
  std::vector<std::uint32_t> indices, region;
};

TubeLevel thinned(const Tube& tube) {
  TubeLevel l;
  for (std::size_t tri = 0; tri < tube.tri_region.size(); ++tri) {
    if (tri % 3 == 0 || (tube.tri_region[tri] == 1 && tri % 32 < 16)) continue;
    l.indices.insert(l.indices.end(), tube.indices.begin() + std::ptrdiff_t(3 * tri), tube.indices.begin() + std::ptrdiff_t(3 * tri + 3));
    l.region.push_back(tube.tri_region[tri]);
  }
  return l;
}

/// Pose `pose` of the tube: bent about z by a growing angle (every fourth pose far from the
/// last), the odd ones jittered.
std::vector<vec3> posed(const Tube& tube, int pose, std::mt19937& rng) {
  std::uniform_real_distribution<float> jitter(-0.02f, 0.02f);
  std::vector<vec3> pos = tube.positions;
  const float bend = pose % 4 == 3 ? 2.5f : 0.2f * float(pose);
  for (vec3& p : pos) {
    const float a = bend * p.y;
    p = vec3(p.x * std::cos(a) - p.y * std::sin(a), p.x * std::sin(a) + p.y * std::cos(a), p.z);
    if (pose % 2 == 1) p += vec3(jitter(rng), jitter(rng), jitter(rng));
  }
  return pos;
}

TEST(LevelDistance, EveryPoseEqualsBruteForceHoweverThePosesJump) {
  const Tube tube = makeTube(13, 16);
  const TubeLevel level = thinned(tube);
  std::vector<std::uint32_t> vertices(tube.positions.size());
  for (std::uint32_t v = 0; v < vertices.size(); ++v) vertices[v] = v;
  LevelDistance distance(level.indices, tube.regions, level.region, vertices);
  std::mt19937 rng(7);
  for (int pose = 0; pose < 12; ++pose) {
    const std::vector<vec3> pos = posed(tube, pose, rng);
    const float expected = bruteForce(tube, pos, level.indices, level.region);
    EXPECT_GT(expected, 0.0f);
    EXPECT_NEAR(distance(pos), expected, 1e-5f) << "pose " << pose;
  }
}

// raiseDistances (the per-vertex distances LOD refinement locks by), pose after pose: each
// vertex's largest distance so far, against brute force; vertices not listed stay untouched.
TEST(LevelDistance, RaisedDistancesAreEachVertexsLargestOverThePoses) {
  const Tube tube = makeTube(13, 16);
  const TubeLevel level = thinned(tube);
  std::vector<std::uint32_t> vertices;
  for (std::uint32_t v = 0; v < tube.positions.size(); v += 2) vertices.push_back(v);  // every other one
  LevelDistance distance(level.indices, tube.regions, level.region, vertices);
  std::vector<float> worst(tube.positions.size(), -1.0f), expected(tube.positions.size(), -1.0f);
  for (std::uint32_t v : vertices) worst[v] = expected[v] = 0.0f;
  std::mt19937 rng(11);
  for (int pose = 0; pose < 8; ++pose) {
    const std::vector<vec3> pos = posed(tube, pose, rng);
    distance.raiseDistances(pos, worst);
    const std::vector<float> each = bruteForceEach(tube, pos, level.indices, level.region);
    for (std::uint32_t v : vertices) expected[v] = std::max(expected[v], each[v]);
    for (std::uint32_t v = 0; v < worst.size(); ++v) ASSERT_NEAR(worst[v], expected[v], 1e-5f) << "pose " << pose << ", vertex " << v;
  }
  EXPECT_GT(*std::max_element(worst.begin(), worst.end()), 0.05f);
}

}  // namespace
}  // namespace ossa::lod
