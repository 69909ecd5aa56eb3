// generateTangents: MikkTSpace's rules on small meshes (tangents.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "ossa/assets/tangents.hpp"

namespace ossa::test {
namespace {

/// A unit quad in z = 0 facing +Z, two triangles, with these corner UVs (v down).
MeshData quad(std::vector<vec2> uvs) {
  MeshData m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.normals.assign(4, vec3(0, 0, 1));
  m.uvs = std::move(uvs);
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

void expectUnitAndOrthogonal(const MeshData& m) {
  ASSERT_EQ(m.tangents.size(), m.positions.size());
  for (std::size_t v = 0; v < m.tangents.size(); ++v) {
    const vec4& t = m.tangents[v];
    ASSERT_TRUE(std::isfinite(t.x) && std::isfinite(t.y) && std::isfinite(t.z)) << v;
    EXPECT_NEAR(glm::length(vec3(t)), 1.0f, 1e-5f) << v;
    EXPECT_NEAR(glm::dot(vec3(t), m.normals[v]), 0.0f, 1e-5f) << v;
    EXPECT_TRUE(t.w == 1.0f || t.w == -1.0f) << v;
  }
}

TEST(Tangents, FlatQuadTangentIsTheDirectionOfIncreasingU) {
  MeshData m = quad({{0, 1}, {1, 1}, {1, 0}, {0, 0}});  // u along +X, image up (v decreasing) along +Y
  ASSERT_TRUE(generateTangents(m, 0));
  expectUnitAndOrthogonal(m);
  for (const vec4& t : m.tangents) {
    EXPECT_NEAR(t.x, 1.0f, 1e-6f);
    EXPECT_EQ(t.w, 1.0f);
  }
  MeshData turned = quad({{0, 0}, {0, 1}, {1, 1}, {1, 0}});  // u along +Y, image up along -X
  ASSERT_TRUE(generateTangents(turned, 0));
  for (const vec4& t : turned.tangents) {
    EXPECT_NEAR(t.y, 1.0f, 1e-6f);
    EXPECT_EQ(t.w, 1.0f);  // cross(+Z, +Y) = -X, the image's up
  }
}

TEST(Tangents, MirroredUvsGiveNegativeHandedness) {
  MeshData m = quad({{1, 1}, {0, 1}, {0, 0}, {1, 0}});  // u mirrored: increases along -X
  ASSERT_TRUE(generateTangents(m, 0));
  expectUnitAndOrthogonal(m);
  for (const vec4& t : m.tangents) {
    EXPECT_NEAR(t.x, -1.0f, 1e-6f);
    EXPECT_EQ(t.w, -1.0f);  // bitangent = w x cross(N, T) = -(-Y) = +Y, the image's up
  }
  MeshData flipped_v = quad({{0, 0}, {1, 0}, {1, 1}, {0, 1}});  // v mirrored
  ASSERT_TRUE(generateTangents(flipped_v, 0));
  for (const vec4& t : flipped_v.tangents) EXPECT_EQ(t.w, -1.0f);
}

TEST(Tangents, OrthogonalToCurvedNormals) {
  MeshData m;  // a 5x5 patch of a sphere, normals from the centre
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) {
      const float th = 0.3f * float(i) - 0.6f, ph = 0.3f * float(j) - 0.6f;
      const vec3 p(std::sin(th) * std::cos(ph), std::sin(ph), std::cos(th) * std::cos(ph));
      m.positions.push_back(p);
      m.normals.push_back(glm::normalize(p));
      m.uvs.emplace_back(float(i) / 4.0f, 1.0f - float(j) / 4.0f);
      m.uvs1.emplace_back(float(j) / 4.0f, 1.0f - float(i) / 4.0f);
    }
  for (std::uint32_t j = 0; j < 4; ++j)
    for (std::uint32_t i = 0; i < 4; ++i) {
      const std::uint32_t a = j * 5 + i;
      m.indices.insert(m.indices.end(), {a, a + 1, a + 6, a, a + 6, a + 5});
    }
  ASSERT_TRUE(generateTangents(m, 0));
  expectUnitAndOrthogonal(m);
  for (const vec4& t : m.tangents) EXPECT_GT(t.x, 0.5f);  // +U runs along +X around the front
  ASSERT_TRUE(generateTangents(m, 1));  // the second set: u along +Y, image up along +X (mirrored)
  expectUnitAndOrthogonal(m);
  for (const vec4& t : m.tangents) {
    EXPECT_GT(t.y, 0.5f);
    EXPECT_EQ(t.w, -1.0f);
  }
}

TEST(Tangents, DegenerateUvsAndPositionsGiveNoNaN) {
  MeshData same = quad({{0.5f, 0.5f}, {0.5f, 0.5f}, {0.5f, 0.5f}, {0.5f, 0.5f}});
  ASSERT_TRUE(generateTangents(same, 0));
  expectUnitAndOrthogonal(same);
  MeshData line = quad({{0, 0}, {1, 0}, {2, 0}, {3, 0}});  // every triangle's UVs on a line
  ASSERT_TRUE(generateTangents(line, 0));
  expectUnitAndOrthogonal(line);
  MeshData collapsed = quad({{0, 1}, {1, 1}, {1, 0}, {0, 0}});
  collapsed.positions.assign(4, vec3(0.25f));  // zero-area triangles
  ASSERT_TRUE(generateTangents(collapsed, 0));
  expectUnitAndOrthogonal(collapsed);
  MeshData nan_uv = quad({{0, 1}, {std::nanf(""), 1}, {1, 0}, {0, 0}});
  ASSERT_TRUE(generateTangents(nan_uv, 0));
  expectUnitAndOrthogonal(nan_uv);
}

TEST(Tangents, AMissingUvSetIsRefused) {
  MeshData m = quad({{0, 1}, {1, 1}, {1, 0}, {0, 0}});
  EXPECT_FALSE(generateTangents(m, 1));  // no uvs1
  EXPECT_FALSE(generateTangents(m, 2));
  EXPECT_TRUE(m.tangents.empty());
  m.normals.clear();
  EXPECT_FALSE(generateTangents(m, 0));
}

}  // namespace
}  // namespace ossa::test
