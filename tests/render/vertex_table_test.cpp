// The vertex attribute table (gpu_types.hpp) and the vertices built from it: the table is
// consistent with the Vertex struct, and a glTF file's TEXCOORD_1 and TANGENT reach the
// vertices createMesh uploads (interleaveVertices).
#include <gtest/gtest.h>

#include <cstring>
#include <set>

#include "gltf/gltf_builder.hpp"
#include "ossa/gpu/gpu.hpp"

namespace ossa {
namespace {

using gpu::kVertexAttributes;
using gpu::Vertex;

TEST(VertexTable, LocationsAreUniqueAndFieldsTileTheVertex) {
  std::set<std::uint32_t> locations;
  std::vector<bool> covered(sizeof(Vertex), false);
  for (const gpu::VertexAttributeDesc& a : kVertexAttributes) {
    EXPECT_TRUE(locations.insert(a.location).second) << a.name << ": location " << a.location << " is taken";
    EXPECT_EQ(a.size, gpu::vertexFormatSize(a.format)) << a.name << ": its field and format differ in size";
    ASSERT_LE(std::size_t(a.offset) + a.size, sizeof(Vertex)) << a.name << " reaches past the vertex";
    for (std::uint32_t b = a.offset; b < a.offset + a.size; ++b) {
      EXPECT_FALSE(covered[b]) << a.name << " overlaps another attribute at byte " << b;
      covered[b] = true;
    }
    EXPECT_NE(a.programs, 0) << a.name << " is read by no vertex program";
    EXPECT_EQ(a.programs & ~gpu::kMeshVerts, 0) << a.name;
  }
  for (std::size_t b = 0; b < covered.size(); ++b) EXPECT_TRUE(covered[b]) << "byte " << b << " is padding";
}

TEST(VertexTable, StaticProgramsReadASubsetWithoutTheSkin) {
  int skinned = 0, statics = 0;
  for (const gpu::VertexAttributeDesc& a : kVertexAttributes) {
    skinned += (a.programs & gpu::kSkinnedVert) != 0;
    statics += (a.programs & gpu::kStaticVert) != 0;
    if (a.id == gpu::VertexAttribute::joints || a.id == gpu::VertexAttribute::weights) {
      EXPECT_EQ(a.programs, gpu::kSkinnedVert) << a.name;
    }
  }
  EXPECT_EQ(skinned, int(std::size(kVertexAttributes)));
  EXPECT_EQ(statics, skinned - 2);
}

const gpu::VertexAttributeDesc& row(gpu::VertexAttribute id) {
  for (const auto& a : kVertexAttributes)
    if (a.id == id) return a;
  throw std::logic_error("no such attribute");
}

/// The float components of attribute `id` of `v`, decoded from its format.
std::vector<float> decoded(const Vertex& v, gpu::VertexAttribute id) {
  const auto& a = row(id);
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(&v) + a.offset;
  std::vector<float> out;
  if (a.format == gpu::VertexFormat::float32x2 || a.format == gpu::VertexFormat::float32x3) {
    out.resize(a.size / 4);
    std::memcpy(out.data(), bytes, a.size);
  } else if (a.format == gpu::VertexFormat::snorm16x4) {
    std::int16_t c[4];
    std::memcpy(c, bytes, sizeof(c));
    for (std::int16_t x : c) out.push_back(std::max(float(x) / 32767.0f, -1.0f));
  }
  return out;
}

TEST(VertexTable, TexCoord1AndTangentFromAFileReachTheVertices) {
  test::GltfBuilder b;
  const std::vector<float> uv0 = {0, 0, 1, 0, 1, 1, 0, 1}, uv1 = {0.25f, 0.5f, 2.0f, -1.5f, 0.125f, 0.75f, 3.0f, 4.0f};
  const std::vector<float> normals = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  const std::vector<float> tangents = {1, 0, 0, 1, 0.6f, 0.8f, 0, -1, 0, 1, 0, 1, -1, 0, 0, -1};
  const std::vector<std::uint16_t> idx = {0, 1, 2, 0, 2, 3};
  const int pos = b.quad();
  test::json prim = {{"attributes", {{"POSITION", pos}, {"NORMAL", b.floats(normals, "VEC3")}, {"TEXCOORD_0", b.floats(uv0, "VEC2")},
                                     {"TEXCOORD_1", b.floats(uv1, "VEC2")}, {"TANGENT", b.floats(tangents, "VEC4")}}},
                     {"indices", b.accessor(idx, 5123, "SCALAR", idx.size())}};
  b.singleMesh(prim);
  auto asset = test::importGltf(b.writeEmbedded());
  ASSERT_TRUE(asset) << asset.error().str();
  ASSERT_EQ(asset->meshes.size(), 1u);
  const MeshData& m = asset->meshes[0];
  ASSERT_EQ(m.uvs1.size(), m.positions.size());
  ASSERT_EQ(m.tangents.size(), m.positions.size());
  const std::vector<Vertex> verts = gpu::interleaveVertices(m);
  ASSERT_EQ(verts.size(), m.positions.size());
  for (std::size_t i = 0; i < verts.size(); ++i) {
    // The importer may reorder vertices: compare each with its own MeshData entry, and that
    // entry with the file's value for its position.
    const std::uint32_t src = m.source_index.empty() ? std::uint32_t(i) : m.source_index[i];
    ASSERT_LT(src, 4u);
    const std::vector<float> u = decoded(verts[i], gpu::VertexAttribute::uv1);
    EXPECT_FLOAT_EQ(u[0], uv1[2 * src]) << "vertex " << i;
    EXPECT_FLOAT_EQ(u[1], uv1[2 * src + 1]) << "vertex " << i;
    const std::vector<float> t = decoded(verts[i], gpu::VertexAttribute::tangent);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(t[std::size_t(k)], tangents[4 * src + std::size_t(k)], 2e-5f) << "vertex " << i << " component " << k;
  }
}

TEST(VertexTable, AMeshWithoutTheNewAttributesGetsTheirDefaults) {
  MeshData m;
  m.positions = {vec3(0), vec3(1, 0, 0), vec3(0, 1, 0)};
  m.normals = {vec3(0, 0, 1), vec3(0, 0, 1), vec3(0, 0, 1)};
  m.indices = {0, 1, 2};
  for (const Vertex& v : gpu::interleaveVertices(m)) {
    EXPECT_EQ(decoded(v, gpu::VertexAttribute::uv1), (std::vector<float>{0.0f, 0.0f}));
    EXPECT_EQ(decoded(v, gpu::VertexAttribute::tangent), (std::vector<float>{1.0f, 0.0f, 0.0f, 1.0f}));
    EXPECT_EQ(v.weights[0], 65535);
    EXPECT_EQ(v.color[3], 255);
  }
}

}  // namespace
}  // namespace ossa
