// glTF errors: one line, the file, a JSON pointer and what is wrong; never a crash or a hang.
#include <gtest/gtest.h>

#include <fstream>

#include "gltf_builder.hpp"

namespace ossa::test {
namespace {

std::string errorFor(GltfBuilder& b) { return errorOf(importGltf(b.writeEmbedded())); }

TEST(GltfErrors, AccessorPastTheEndOfItsBufferView) {
  GltfBuilder b;
  const int pos = b.quad();
  const int idx = b.accessor(std::vector<std::uint16_t>{0, 1, 2, 0, 2, 3}, 5123, "SCALAR", 6);
  b.doc["accessors"][idx]["count"] = 7;
  b.doc["meshes"] = json::array({{{"primitives", json::array({{{"attributes", {{"POSITION", pos}}}},
                                                               {{"attributes", {{"POSITION", pos}}}, {"indices", idx}}})}}});
  b.doc["nodes"] = json::array({{{"mesh", 0}}});
  const std::string e = errorFor(b);
  EXPECT_NE(e.find("model.gltf: /meshes/0/primitives/1/indices: accessor 1 reads past the end of bufferView 1"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST(GltfErrors, StrideAndBufferViewBounds) {
  GltfBuilder b;
  b.singleMesh({{"attributes", {{"POSITION", b.quad()}}}});
  b.doc["bufferViews"][0]["byteStride"] = 6;
  EXPECT_NE(errorFor(b).find("/bufferViews/0/byteStride: byteStride 6 is not a multiple of 4"), std::string::npos) << errorFor(b);
  b.doc["bufferViews"][0]["byteStride"] = 8;
  EXPECT_NE(errorFor(b).find("byteStride 8 is smaller than an element of accessor 0 (12 bytes)"), std::string::npos) << errorFor(b);
  b.doc["bufferViews"][0].erase("byteStride");
  b.doc["bufferViews"][0]["byteLength"] = 4096;
  EXPECT_NE(errorFor(b).find("/bufferViews/0: bufferView 0 reads past the end of buffer 0"), std::string::npos) << errorFor(b);
}

TEST(GltfErrors, IndexOutOfRangeAndNaN) {
  GltfBuilder b;
  b.singleMesh({{"attributes", {{"POSITION", b.quad()}}}, {"indices", b.accessor(std::vector<std::uint8_t>{0, 1, 9}, 5121, "SCALAR", 3)}});
  EXPECT_NE(errorFor(b).find("/meshes/0/primitives/0/indices: index 9 (element 2) is out of range (4 vertices)"), std::string::npos);
  GltfBuilder n;
  n.doc["nodes"] = json::array({{{"name", "j"}}, {{"mesh", 0}, {"skin", 0}}});
  n.doc["meshes"] = json::array({{{"primitives", json::array({{{"attributes", {{"POSITION", n.quad()}}}}})}}});
  std::vector<float> ibm(16, 0.0f);
  ibm[0] = std::nanf("");
  n.doc["skins"] = json::array({{{"joints", {0}}, {"inverseBindMatrices", n.floats(ibm, "MAT4")}}});
  EXPECT_NE(errorFor(n).find("/skins/0/inverseBindMatrices: accessor 1 element 0 is not a finite number"), std::string::npos) << errorFor(n);
}

TEST(GltfErrors, NodeCyclesAreErrorsNotHangs) {
  GltfBuilder self;
  self.doc["nodes"] = json::array({{{"children", {0}}}});
  EXPECT_NE(errorFor(self).find("/nodes/0/children/0: node 0 is its own child"), std::string::npos) << errorFor(self);
  GltfBuilder loop;
  loop.doc["nodes"] = json::array({{{"children", {1}}}, {{"children", {2}}}, {{"children", {0}}}});
  EXPECT_NE(errorFor(loop).find("is its own ancestor (a node cycle)"), std::string::npos) << errorFor(loop);
  GltfBuilder two;
  two.doc["nodes"] = json::array({{{"children", {2}}}, {{"children", {2}}}, json::object()});
  EXPECT_NE(errorFor(two).find("node 2 has two parents"), std::string::npos) << errorFor(two);
}

TEST(GltfErrors, NestingBombDoesNotOverflowTheStack) {
  const std::string bomb = "{\"asset\":{\"version\":\"2.0\"},\"extras\":" + std::string(1000000, '[') + std::string(1000000, ']') + "}";
  const std::string e = errorOf(importGltf(writeText(bomb)));
  EXPECT_NE(e.find("JSON is nested deeper than 64 levels"), std::string::npos) << e.substr(0, 200);
}

TEST(GltfErrors, BadJsonHasALine) {
  auto r = importGltf(writeText("{\"asset\": {\"version\": \"2.0\"},\n\"nodes\": [ }"));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::parse);
  EXPECT_EQ(r.error().line, 2);
}

TEST(GltfErrors, GlbTruncatedAndLengthPastTheEnd) {
  GltfBuilder b;
  b.singleMesh({{"attributes", {{"POSITION", b.quad()}}}});
  const std::string glb = b.glbBytes();
  EXPECT_NE(errorOf(importGltf(writeText(glb.substr(0, 12), "a.glb"))).find("header is truncated"), std::string::npos);
  EXPECT_NE(errorOf(importGltf(writeText(glb.substr(0, glb.size() - 8), "b.glb"))).find("length field"), std::string::npos);
  std::string chunk = glb;
  const std::uint32_t huge = 1u << 30;
  std::memcpy(chunk.data() + 12, &huge, 4);
  EXPECT_NE(errorOf(importGltf(writeText(chunk, "c.glb"))).find("glb chunk 0 (1073741824 bytes) runs past the end"), std::string::npos);
}

TEST(GltfErrors, BufferUriLeavingTheFolderIsRefused) {
  GltfBuilder b;
  b.singleMesh({{"attributes", {{"POSITION", b.quad()}}}});
  json d = b.doc;
  d["buffers"] = json::array({{{"byteLength", b.bin.size()}, {"uri", "../model.bin"}}});
  const std::string e = errorOf(importGltf(writeText(d.dump())));
  EXPECT_NE(e.find("/buffers/0/uri: buffer URI '../model.bin' leaves the model's folder"), std::string::npos) << e;
  d["buffers"][0]["uri"] = "/etc/passwd";
  EXPECT_NE(errorOf(importGltf(writeText(d.dump()))).find("is absolute"), std::string::npos);
}

TEST(GltfErrors, HugeCountsAndLimits) {
  GltfBuilder b;
  b.singleMesh({{"attributes", {{"POSITION", b.quad()}}}, {"indices", b.accessor(std::vector<std::uint16_t>{0, 1, 2}, 5123, "SCALAR", 3)}});
  b.doc["accessors"][0]["count"] = 4000000000ull;  // refused by the vertex limit before anything is read
  EXPECT_NE(errorFor(b).find("the model has 4000000000 vertices, over the limit max_vertices"), std::string::npos) << errorFor(b);
  b.doc["accessors"][0]["count"] = 4;
  b.doc["accessors"][1]["count"] = 4000000000ull;  // checked against its bufferView before it is allocated
  EXPECT_NE(errorFor(b).find("/meshes/0/primitives/0/indices: accessor 1 reads past the end of bufferView 1"), std::string::npos) << errorFor(b);
  b.doc["accessors"][1]["count"] = 3;
  ImportOptions o;
  o.limits.max_vertices = 3;
  auto r = importGltf(b.writeEmbedded(), o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::limit);
}

TEST(GltfErrors, NotGltf2) {
  EXPECT_NE(errorOf(importGltf(writeText("{\"asset\": {\"version\": \"1.0\"}}"))).find("/asset/version: glTF version 1.0 is not supported"),
            std::string::npos);
  EXPECT_NE(errorOf(importGltf(writeText("{\"nodes\": []}"))).find("/asset: is missing"), std::string::npos);
}

}  // namespace
}  // namespace ossa::test
