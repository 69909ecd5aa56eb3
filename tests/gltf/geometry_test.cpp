// glTF geometry: index types, modes, sparse and quantized accessors, primitives, files.
#include <gtest/gtest.h>

#include "gltf_builder.hpp"

namespace ossa::test {
namespace {

TEST(GltfGeometry, IndexTypesAndNonIndexed) {
  for (int ctype : {5121, 5123, 5125, 0}) {
    GltfBuilder b;
    const int pos = b.quad();
    json prim = {{"attributes", {{"POSITION", pos}, {"NORMAL", b.floats({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3")}}}};
    if (ctype == 5121) prim["indices"] = b.accessor(std::vector<std::uint8_t>{0, 1, 2, 0, 2, 3}, ctype, "SCALAR", 6);
    if (ctype == 5123) prim["indices"] = b.accessor(std::vector<std::uint16_t>{0, 1, 2, 0, 2, 3}, ctype, "SCALAR", 6);
    if (ctype == 5125) prim["indices"] = b.accessor(std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}, ctype, "SCALAR", 6);
    b.singleMesh(prim);
    auto r = importGltf(b.writeEmbedded());
    ASSERT_TRUE(r) << errorOf(r);
    ASSERT_EQ(r->meshes.size(), 1u);
    EXPECT_EQ(r->meshes[0].vertexCount(), 4u);
    EXPECT_EQ(r->meshes[0].triangleCount(), ctype == 0 ? 1u : 2u) << ctype;  // 4 non-indexed vertices: one triangle
    EXPECT_EQ(r->meshes[0].indices[5 % r->meshes[0].indices.size()], ctype == 0 ? 2u : 3u);
  }
}

TEST(GltfGeometry, NoNormalsGivesFlatNormals) {
  GltfBuilder b;
  // Two triangles folded 90 degrees along the x axis, sharing vertices 0 and 1.
  b.singleMesh({{"attributes", {{"POSITION", b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}, "VEC3")}}},
                {"indices", b.accessor(std::vector<std::uint8_t>{0, 1, 2, 1, 0, 3}, 5121, "SCALAR", 6)}});
  auto r = importGltf(b.writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  const MeshData& m = r->meshes[0];
  ASSERT_EQ(m.vertexCount(), 6u);  // each corner its own vertex, as the spec asks
  EXPECT_EQ(m.source_index, (std::vector<std::uint32_t>{0, 1, 2, 1, 0, 3}));
  EXPECT_EQ(m.source_positions, 4u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(m.normals[static_cast<std::size_t>(k)].z, 1.0f, 1e-6f);
  for (int k = 3; k < 6; ++k) EXPECT_NEAR(m.normals[static_cast<std::size_t>(k)].y, 1.0f, 1e-6f);  // (p0 - p1) x (p3 - p1)
}

TEST(GltfGeometry, StripsAndFansAreTriangulatedLinesSkipped) {
  GltfBuilder b;
  const int pos = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0}, "VEC3");
  b.doc["meshes"] = json::array({{{"primitives", json::array({{{"attributes", {{"POSITION", pos}}}, {"mode", 5}},
                                                               {{"attributes", {{"POSITION", pos}}}, {"mode", 6}},
                                                               {{"attributes", {{"POSITION", pos}}}, {"mode", 1}}})}}});
  b.doc["nodes"] = json::array({{{"mesh", 0}}});
  auto r = importGltf(b.writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  ASSERT_EQ(r->meshes.size(), 2u);
  // No normals: flat, each corner its own vertex; source_index gives the file's vertex per corner.
  EXPECT_EQ(r->meshes[0].source_index, (std::vector<std::uint32_t>{0, 1, 2, 2, 1, 3, 2, 3, 4}));
  EXPECT_EQ(r->meshes[1].source_index, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4}));
  EXPECT_TRUE(hasWarning(*r, "/meshes/0/primitives/2: a primitive of points or lines (mode 1) is skipped"));
  // Strip triangles keep one winding: every normal faces +Z.
  for (const vec3& n : r->meshes[0].normals) EXPECT_GT(n.z, 0.99f);
}

TEST(GltfGeometry, VertexColorsRgbAndNormalizedRgba) {
  GltfBuilder b;
  const int pos = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
  const int rgb = b.floats({1, 0, 0, 0, 1, 0, 0, 0, 1}, "VEC3");
  b.singleMesh({{"attributes", {{"POSITION", pos}, {"COLOR_0", rgb}}}});
  auto r = importGltf(b.writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  ASSERT_EQ(r->meshes[0].colors.size(), r->meshes[0].vertexCount());
  EXPECT_EQ(r->meshes[0].colors[r->meshes[0].source_index[1] == 1 ? 1 : 0], vec4(0, 1, 0, 1));  // alpha 1 for RGB
  const int rgba = b.accessor(std::vector<std::uint16_t>{65535, 0, 0, 32768, 0, 65535, 0, 0, 0, 0, 65535, 65535}, 5123, "VEC4", 3, true);
  b.doc["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = rgba;
  auto n = importGltf(b.writeEmbedded());
  ASSERT_TRUE(n) << errorOf(n);
  EXPECT_NEAR(n->meshes[0].colors[0].a, 32768.0f / 65535.0f, 1e-6f);
  EXPECT_EQ(n->meshes[0].colors[2], vec4(0, 0, 1, 1));
}

TEST(GltfGeometry, SparseAccessorSubstitutes) {
  GltfBuilder b;
  const int pos = b.quad();
  const int iv = b.view(std::vector<std::uint16_t>{2, 0}.data(), 4);
  const std::vector<float> vals{5, 5, 5, 7, 7, 7};
  const int vv = b.view(vals.data(), vals.size() * 4);
  b.doc["accessors"][pos]["sparse"] = {{"count", 2},
                                       {"indices", {{"bufferView", iv}, {"componentType", 5123}}},
                                       {"values", {{"bufferView", vv}}}};
  b.singleMesh({{"attributes", {{"POSITION", pos}}}});
  auto r = importGltf(b.writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  EXPECT_EQ(r->meshes[0].positions[2], vec3(5.0f));
  EXPECT_EQ(r->meshes[0].positions[0], vec3(7.0f));
  EXPECT_EQ(r->meshes[0].positions[1], vec3(1, 0, 0));
}

TEST(GltfGeometry, SparseWithoutBufferViewIsZerosPlusValues) {
  GltfBuilder b;
  const int iv = b.view(std::vector<std::uint8_t>{1, 0, 0, 0}.data(), 1);
  const std::vector<float> vals{0, 3, 0};
  const int vv = b.view(vals.data(), 12);
  b.doc["accessors"] = json::array({{{"componentType", 5126}, {"type", "VEC3"}, {"count", 3},
                                     {"sparse", {{"count", 1}, {"indices", {{"bufferView", iv}, {"componentType", 5121}}},
                                                 {"values", {{"bufferView", vv}}}}}}});
  b.singleMesh({{"attributes", {{"POSITION", 0}}}});
  auto r = importGltf(b.writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  EXPECT_EQ(r->meshes[0].positions[0], vec3(0.0f));
  EXPECT_EQ(r->meshes[0].positions[1], vec3(0, 3, 0));
}

TEST(GltfGeometry, NormalizedAndQuantizedAttributes) {
  GltfBuilder b;
  b.doc["extensionsUsed"] = {"KHR_mesh_quantization"};
  b.doc["extensionsRequired"] = {"KHR_mesh_quantization"};
  // int16 positions (not normalized, padded to 8 bytes per vertex), normalized u8 UVs, normalized i8 normals.
  const std::vector<std::int16_t> p{0, 0, 0, 0, 100, 0, 0, 0, 0, 200, 0, 0};
  const int pv = b.view(p.data(), p.size() * 2, 8);
  b.doc["accessors"].push_back({{"bufferView", pv}, {"componentType", 5122}, {"type", "VEC3"}, {"count", 3}});
  const int uv = b.accessor(std::vector<std::uint8_t>{0, 255, 255, 0, 51, 102}, 5121, "VEC2", 3, true);
  const int nv = b.accessor(std::vector<std::int8_t>{0, 0, 127, 0, 0, 127, 0, -128, 0, 0, 0, 0}, 5120, "VEC3", 3, true);
  b.doc["accessors"][nv]["count"] = 3;
  b.singleMesh({{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", uv}, {"NORMAL", nv}}}});
  auto r = importGltf(b.writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  const MeshData& m = r->meshes[0];
  EXPECT_EQ(m.positions[1], vec3(100, 0, 0));
  EXPECT_EQ(m.positions[2], vec3(0, 200, 0));
  EXPECT_EQ(m.uvs[0], vec2(0, 1));
  EXPECT_NEAR(m.uvs[2].x, 0.2f, 1e-6f);
  EXPECT_NEAR(m.uvs[2].y, 0.4f, 1e-6f);
  EXPECT_NEAR(m.normals[0].z, 1.0f, 1e-6f);
  EXPECT_NEAR(m.normals[2].y, -1.0f, 1e-6f);  // -128 maps to -1 (clamped)
}

TEST(GltfGeometry, SeveralPrimitivesAreSeveralMeshesWithTheirMaterials) {
  GltfBuilder b;
  const int pos = b.quad();
  b.doc["materials"] = json::array({{{"name", "red"}}, {{"name", "blue"}}});
  b.doc["meshes"] = json::array({{{"name", "body"}, {"primitives", json::array({{{"attributes", {{"POSITION", pos}}}, {"material", 1}},
                                                                                {{"attributes", {{"POSITION", pos}}}, {"material", 0}}})}}});
  b.doc["nodes"] = json::array({{{"mesh", 0}}});
  auto r = importGltf(b.writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  ASSERT_EQ(r->meshes.size(), 2u);
  EXPECT_EQ(r->meshes[0].material, 1);
  EXPECT_EQ(r->meshes[1].material, 0);
  EXPECT_EQ(r->meshes[0].name, "body/0");
}

TEST(GltfGeometry, ExternalBinAndGlbGiveTheSameMesh) {
  GltfBuilder b;
  const int pos = b.quad();
  const int uv = b.floats({0, 0, 1, 0, 1, 1, 0, 1}, "VEC2");
  const int nrm = b.floats({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3");
  b.singleMesh({{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv}, {"NORMAL", nrm}}},
                {"indices", b.accessor(std::vector<std::uint16_t>{0, 1, 2, 0, 2, 3}, 5123, "SCALAR", 6)}});
  auto a = importGltf(b.writeExternal());
  auto g = importGltf(b.writeGlb());
  auto e = importGltf(b.writeEmbedded());
  ASSERT_TRUE(a) << errorOf(a);
  ASSERT_TRUE(g) << errorOf(g);
  ASSERT_TRUE(e) << errorOf(e);
  EXPECT_EQ(a->meshes[0].positions, g->meshes[0].positions);
  EXPECT_EQ(a->meshes[0].uvs, e->meshes[0].uvs);
  EXPECT_EQ(g->meshes[0].indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_EQ(g->format, "gltf");
}

TEST(GltfGeometry, SniffsByContentAndExtension) {
  auto imp = makeGltfImporter();
  EXPECT_TRUE(imp->sniff("glTF\x02\0\0\0"));
  EXPECT_TRUE(imp->sniff("  {\n \"asset\": {\"version\": \"2.0\"}}"));
  EXPECT_FALSE(imp->sniff("{\"foo\": 1}"));
  EXPECT_TRUE(imp->sniff("{\"accessors\": [{\"count\": 3}], \"bufferViews\": [{}]"));  // "asset" past the sniffed head
  EXPECT_FALSE(imp->sniff("{\"nodes\": 1}"));
  EXPECT_FALSE(imp->sniff("<?xml version=\"1.0\"?><COLLADA>"));
  const auto ext = imp->extensions();
  EXPECT_NE(std::find(ext.begin(), ext.end(), ".glb"), ext.end());
  // A .dat file with glTF content is found by the registry through the sniff.
  GltfBuilder b;
  b.singleMesh({{"attributes", {{"POSITION", b.quad()}}}});
  ImporterRegistry reg;
  reg.add(makeGltfImporter());
  auto r = reg.import(b.writeEmbedded("model.dat"));
  ASSERT_TRUE(r) << errorOf(r);
  EXPECT_EQ(r->meshes.size(), 1u);
}

}  // namespace
}  // namespace ossa::test
