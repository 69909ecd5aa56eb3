#include "ossa/assets/mesh_builder.hpp"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

namespace ossa {
namespace {

FloatView view(const std::vector<float>& v, std::size_t width) { return {v.data(), v.size() / width, width, width}; }

// A unit square split in two triangles, in z = 0: positions 0..3 counter-clockwise.
const std::vector<float> kSquare = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};

TEST(MeshBuilder, SharedCornersBecomeOneVertex) {
  MeshSources s;
  s.positions = view(kSquare, 3);
  MeshBuilder b(s);
  const std::uint32_t p = b.part("");
  const std::uint32_t v0 = b.addCorner(p, {0}), v1 = b.addCorner(p, {1}), v2 = b.addCorner(p, {2});
  b.addTriangle(p, v0, v1, v2);
  const std::uint32_t w0 = b.addCorner(p, {0}), w2 = b.addCorner(p, {2}), w3 = b.addCorner(p, {3});
  b.addTriangle(p, w0, w2, w3);
  EXPECT_EQ(w0, v0);
  EXPECT_EQ(w2, v2);
  auto meshes = b.finish("square");
  ASSERT_EQ(meshes.size(), 1u);
  const MeshData& m = meshes[0].mesh;
  EXPECT_EQ(m.name, "square");
  EXPECT_EQ(m.vertexCount(), 4u);
  EXPECT_EQ(m.indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_EQ(m.source_index, (std::vector<std::uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(m.source_positions, 4u);
  EXPECT_TRUE(m.uvs.empty());
  EXPECT_TRUE(m.colors.empty());
  EXPECT_TRUE(meshes[0].influence_index.empty());
  // No corner had a normal: smooth (here flat) +Z normals.
  for (const vec3& n : m.normals) EXPECT_NEAR(glm::distance(n, vec3(0, 0, 1)), 0.0f, 1e-6f);
}

TEST(MeshBuilder, EveryAttributeSplitsVerticesAtSeams) {
  const std::vector<float> normals = {0, 0, 1, 0, 0, 2};       // the second is not unit: renormalised
  const std::vector<float> uvs = {0, 0, 1, 0, 0.25f, 0.5f};
  const std::vector<float> colors = {1, 0, 0, 0, 1, 0};        // RGB: alpha 1
  MeshSources s;
  s.positions = view(kSquare, 3);
  s.normals = view(normals, 3);
  s.uvs = view(uvs, 2);
  s.colors = view(colors, 3);
  s.flip_v = true;
  MeshBuilder b(s);
  const std::uint32_t p = b.part("");
  const std::uint32_t a = b.addCorner(p, {0, 0, 0, 0});
  EXPECT_EQ(b.addCorner(p, {0, 0, 0, 0}), a);
  EXPECT_NE(b.addCorner(p, {0, 1, 0, 0}), a) << "another normal";
  EXPECT_NE(b.addCorner(p, {0, 0, 1, 0}), a) << "another uv";
  EXPECT_NE(b.addCorner(p, {0, 0, 0, 1}), a) << "another colour";
  EXPECT_NE(b.addCorner(p, {0, 0, 0, 0, 5}), a) << "another influence set";
  const std::uint32_t c = b.addCorner(p, {2, 1, 2, kNoIndex});
  b.addTriangle(p, a, 1, c);
  auto meshes = b.finish("m");
  ASSERT_EQ(meshes.size(), 1u);
  const MeshData& m = meshes[0].mesh;
  EXPECT_EQ(m.vertexCount(), 6u);
  EXPECT_EQ(m.source_index, (std::vector<std::uint32_t>{0, 0, 0, 0, 0, 2}));
  EXPECT_EQ(m.normals[1], vec3(0, 0, 1));
  EXPECT_EQ(m.uvs[5], vec2(0.25f, 0.5f)) << "v flipped: 1 - 0.5";
  EXPECT_EQ(m.uvs[0], vec2(0.0f, 1.0f));
  EXPECT_EQ(m.colors[0], vec4(1, 0, 0, 1));
  EXPECT_EQ(m.colors[3], vec4(0, 1, 0, 1));
  EXPECT_EQ(m.colors[5], vec4(1.0f)) << "a corner without a colour is white";
  EXPECT_EQ(meshes[0].influence_index, (std::vector<std::uint32_t>{0, 0, 0, 0, 5, 2}));
}

TEST(MeshBuilder, OutOfRangeIndicesAreRefusedAndNamed) {
  const std::vector<float> uvs = {0, 0};
  MeshSources s;
  s.positions = view(kSquare, 3);
  s.uvs = view(uvs, 2);
  MeshBuilder b(s);
  const std::uint32_t p = b.part("");
  EXPECT_EQ(b.addCorner(p, {4}), kNoIndex);
  EXPECT_EQ(b.badAttribute({4}), CornerAttribute::position);
  EXPECT_EQ(b.addCorner(p, {0, 0}), kNoIndex) << "there are no normals";
  EXPECT_EQ(b.badAttribute({0, 0}), CornerAttribute::normal);
  EXPECT_EQ(b.addCorner(p, {0, kNoIndex, 1}), kNoIndex);
  EXPECT_EQ(b.badAttribute({0, kNoIndex, 1}), CornerAttribute::uv);
  EXPECT_EQ(b.sourceCount(CornerAttribute::uv), 1u);
  EXPECT_EQ(b.badAttribute({0, kNoIndex, 0, 0}), CornerAttribute::color);
  EXPECT_EQ(b.badAttribute({3, kNoIndex, 0}), CornerAttribute::none);
  EXPECT_TRUE(b.finish("m").empty()) << "no triangles, no mesh";
}

TEST(MeshBuilder, TransformsPositionsAndNormals) {
  const std::vector<float> normals = {0, 0, 1};
  MeshSources s;
  s.positions = view(kSquare, 3);
  s.normals = view(normals, 3);
  const mat3 zUp(vec3(1, 0, 0), vec3(0, 0, -1), vec3(0, 1, 0));  // (x, y, z) -> (x, z, -y)
  s.position_transform = glm::scale(mat4(1.0f), vec3(0.01f)) * mat4(zUp);
  s.normal_transform = zUp;
  MeshBuilder b(s);
  const std::uint32_t p = b.part("");
  std::uint32_t v[3];
  for (std::uint32_t i = 0; i < 3; ++i) v[i] = b.addCorner(p, {i + 1, 0});
  b.addPolygon(p, v);
  const MeshData m = b.finish("m")[0].mesh;
  EXPECT_NEAR(glm::distance(m.positions[1], vec3(0.01f, 0, -0.01f)), 0.0f, 1e-7f);
  EXPECT_NEAR(glm::distance(m.normals[0], vec3(0, 1, 0)), 0.0f, 1e-7f);
}

TEST(MeshBuilder, PartsBecomeNamedMeshes) {
  MeshSources s;
  s.positions = view(kSquare, 3);
  MeshBuilder b(s);
  const std::uint32_t pa = b.part("a"), pb = b.part("b"), pe = b.part("empty");
  EXPECT_EQ(b.part("a"), pa);
  std::uint32_t quad[4];
  for (std::uint32_t i = 0; i < 4; ++i) quad[i] = b.addCorner(pa, {i});
  b.addPolygon(pa, quad);
  std::uint32_t tri[3];
  for (std::uint32_t i = 0; i < 3; ++i) tri[i] = b.addCorner(pb, {i + 1});
  b.addPolygon(pb, tri);
  EXPECT_EQ(b.triangleCount(pa), 2u);
  EXPECT_EQ(b.triangleCount(pe), 0u);
  auto meshes = b.finish("g");
  ASSERT_EQ(meshes.size(), 2u) << "the empty part is dropped";
  EXPECT_EQ(meshes[0].mesh.name, "g/a");
  EXPECT_EQ(meshes[1].mesh.name, "g/b");
  EXPECT_EQ(meshes[1].key, "b");
  EXPECT_EQ(meshes[1].mesh.vertexCount(), 3u) << "vertices are per part";
  EXPECT_EQ(meshes[1].mesh.indices, (std::vector<std::uint32_t>{0, 1, 2}));
}

TEST(MeshBuilder, PolygonWithAHoleIsCut) {
  // Outer square 0..3 (side 4), hole square 4..7 (side 2), no normals.
  const std::vector<float> pos = {0, 0, 0, 4, 0, 0, 4, 4, 0, 0, 4, 0, 1, 1, 0, 3, 1, 0, 3, 3, 0, 1, 3, 0};
  MeshSources s;
  s.positions = view(pos, 3);
  MeshBuilder b(s);
  const std::uint32_t p = b.part("");
  std::vector<std::uint32_t> v;
  for (std::uint32_t i = 0; i < 8; ++i) v.push_back(b.addCorner(p, {i}));
  const std::vector<std::uint32_t> sizes = {4, 4};
  EXPECT_TRUE(b.addPolygonWithHoles(p, v, sizes));
  const MeshData m = b.finish("m")[0].mesh;
  float area = 0.0f;
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const vec3 a = m.positions[m.indices[t]], c1 = m.positions[m.indices[t + 1]], c2 = m.positions[m.indices[t + 2]];
    const vec3 g = (a + c1 + c2) / 3.0f;
    EXPECT_FALSE(g.x > 1 && g.x < 3 && g.y > 1 && g.y < 3) << "a triangle covers the hole";
    area += 0.5f * glm::cross(c1 - a, c2 - a).z;
  }
  EXPECT_NEAR(area, 12.0f, 1e-4f);
}

TEST(MeshBuilder, StripsAndFansKeepTheWindingAndSkipDegenerates) {
  const std::vector<float> pos = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0};
  MeshSources s;
  s.positions = view(pos, 3);
  MeshBuilder b(s);
  const std::uint32_t p = b.part("");
  std::vector<std::uint32_t> v;
  for (std::uint32_t i = 0; i < 5; ++i) v.push_back(b.addCorner(p, {i}));
  b.addStrip(p, v);
  EXPECT_EQ(b.triangleCount(p), 3u);
  const std::vector<std::uint32_t> degenerate = {0, 1, 1, 2};
  b.addStrip(p, degenerate);  // (0 1 1) and (1 1 2) are skipped
  EXPECT_EQ(b.triangleCount(p), 3u);
  b.addFan(p, std::vector<std::uint32_t>{0, 1, 3, 2});
  EXPECT_EQ(b.triangleCount(p), 5u);
  const MeshData m = b.finish("m")[0].mesh;
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const vec3 a = m.positions[m.indices[t]], c1 = m.positions[m.indices[t + 1]], c2 = m.positions[m.indices[t + 2]];
    EXPECT_GT(glm::cross(c1 - a, c2 - a).z, 0.0f) << "triangle " << t / 3;
  }
}

TEST(MeshBuilder, SmoothNormalsAreAngleWeightedAcrossSeams) {
  // Three faces of a unit cube meeting at the origin, the origin split into
  // three vertices (a seam): each gets the angle-weighted mean.
  MeshData m;
  m.positions = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0},   // -z face
                 {0, 0, 0}, {1, 0, 0}, {0, 0, 1},   // -y face
                 {0, 0, 0}, {0, 0, 1}, {0, 1, 0}};  // -x face
  m.source_index = {0, 1, 2, 0, 2, 3, 0, 3, 1};
  m.source_positions = 4;
  m.indices = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  smoothNormals(m);
  ASSERT_EQ(m.normals.size(), 9u);
  for (std::size_t v : {0u, 3u, 6u})
    EXPECT_NEAR(glm::distance(m.normals[v], -glm::normalize(vec3(1, 1, 1))), 0.0f, 1e-6f) << v;
  // Position 1 (0,1,0) lies on the -z and -x faces, 90 degrees each.
  EXPECT_NEAR(glm::distance(m.normals[1], -glm::normalize(vec3(1, 0, 1))), 0.0f, 1e-6f);
  EXPECT_EQ(m.normals[1], m.normals[8]);
}

TEST(MeshBuilder, SmoothNormalsOfADegenerateTriangleAreUp) {
  MeshData m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  m.source_index = {0, 1, 2};
  m.indices = {0, 1, 2};
  smoothNormals(m);
  for (const vec3& n : m.normals) EXPECT_EQ(n, vec3(0, 1, 0));
}

TEST(MeshBudget, CountsAgainstTheLimits) {
  ImportLimits limits;
  limits.max_vertices = 10;
  limits.max_triangles = 4;
  MeshBudget budget(limits);
  EXPECT_TRUE(budget.add(6, 2).ok());
  EXPECT_TRUE(budget.add(4, 2).ok()) << "exactly at the limits";
  Status over = budget.add(1, 0);
  ASSERT_FALSE(over.ok());
  EXPECT_EQ(over.error().code, Errc::limit);
  EXPECT_EQ(over.error().message, "the model has 11 vertices (so far), over the limit max_vertices = 10");
  EXPECT_EQ(budget.vertices(), 11u);

  MeshBudget tris(limits);
  Status t = tris.add(3, 5);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().message.find("5 triangles (so far)"), std::string::npos) << t.error().message;

  MeshBudget hard(ImportLimits{.max_vertices = 0, .max_triangles = 0});
  EXPECT_TRUE(hard.add(MeshBudget::kMaxVerticesAndTriangles / 2, MeshBudget::kMaxVerticesAndTriangles / 2).ok());
  Status cap = hard.add(1, 0);
  ASSERT_FALSE(cap.ok());
  EXPECT_EQ(cap.error().code, Errc::invalid_data);
  EXPECT_NE(cap.error().message.find("more than 64000000 vertices and triangles"), std::string::npos);
}

}  // namespace
}  // namespace ossa
