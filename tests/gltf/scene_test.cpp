// glTF nodes, scenes and skins.
#include <gtest/gtest.h>

#include "gltf_builder.hpp"

namespace ossa::test {
namespace {

TEST(GltfScene, TrsAndMatrixNodes) {
  GltfBuilder b;
  b.doc["nodes"] = json::array({{{"name", "a"}, {"translation", {1, 2, 3}}, {"rotation", {0, 0.7071068, 0, 0.7071068}}, {"scale", {2, 2, 2}}, {"children", {1}}},
                                {{"name", "b"}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 4, 5, 6, 1}}}});
  auto r = importGltf(b.writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  const SkeletonData& s = r->skeleton;
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.parents[1], 0);
  EXPECT_EQ(s.rest[0].translation, vec3(1, 2, 3));
  EXPECT_NEAR(s.rest[0].rotation.y, 0.7071068f, 1e-6f);
  EXPECT_EQ(s.rest[0].scale, vec3(2.0f));
  EXPECT_EQ(s.rest[1].translation, vec3(4, 5, 6));
  EXPECT_EQ(s.rest_matrix[1][3], vec4(4, 5, 6, 1));
}

TEST(GltfScene, ChildBeforeParentInTheFileIsReordered) {
  GltfBuilder b;
  b.doc["nodes"] = json::array({{{"name", "child"}}, {{"name", "root"}, {"children", {0}}}});
  auto r = importGltf(b.writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  EXPECT_EQ(r->skeleton.names[0], "root");
  EXPECT_EQ(r->skeleton.parents[1], 0);
}

TEST(GltfScene, DefaultSceneElseTheFirst) {
  GltfBuilder b;
  const int pos = b.quad();
  b.doc["meshes"] = json::array({{{"primitives", json::array({{{"attributes", {{"POSITION", pos}}}}})}}});
  b.doc["nodes"] = json::array({{{"name", "one"}, {"mesh", 0}}, {{"name", "two"}, {"mesh", 0}}, {{"name", "three"}, {"mesh", 0}}});
  b.doc["scenes"] = json::array({{{"nodes", {0}}}, {{"nodes", {1, 2}}}});
  b.doc["scene"] = 1;
  auto r = importGltf(b.writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  // Scene 1: a mesh instanced by two nodes, each bound rigidly to its own node.
  ASSERT_EQ(r->meshes.size(), 2u);
  EXPECT_EQ(r->skeleton.names[static_cast<std::size_t>(r->meshes[0].skin.joints[0])], "two");
  EXPECT_EQ(r->skeleton.names[static_cast<std::size_t>(r->meshes[1].skin.joints[0])], "three");
  EXPECT_TRUE(r->meshes[0].skin.rigid);
  b.doc.erase("scene");
  auto first = importGltf(b.writeEmbedded());
  ASSERT_TRUE(first) << errorOf(first);
  ASSERT_EQ(first->meshes.size(), 1u);
  EXPECT_EQ(first->skeleton.names[static_cast<std::size_t>(first->meshes[0].skin.joints[0])], "one");
}

/// A two-joint skin; the mesh node has its own (ignored) transform.
GltfBuilder skinned(bool with_ibm, int sets) {
  GltfBuilder b;
  const int pos = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
  json attrs = {{"POSITION", pos}};
  for (int s = 0; s < sets; ++s) {
    attrs["JOINTS_" + std::to_string(s)] = b.accessor(std::vector<std::uint8_t>{0, 1, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0}, 5121, "VEC4", 3);
    attrs["WEIGHTS_" + std::to_string(s)] = b.floats({0.5f, 0.25f, 0, 0, 1, 0, 0, 0, 0.5f, 0.5f, 0, 0}, "VEC4");
  }
  b.doc["meshes"] = json::array({{{"primitives", json::array({{{"attributes", attrs}}})}}});
  json skin = {{"joints", {2, 1}}, {"skeleton", 1}};
  if (with_ibm) skin["inverseBindMatrices"] = b.floats({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1,  //
                                                        1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1}, "MAT4");
  b.doc["skins"] = json::array({skin});
  // Joint 2 is not under `skeleton` (node 1): allowed.
  b.doc["nodes"] = json::array({{{"name", "body"}, {"mesh", 0}, {"skin", 0}, {"translation", {10, 0, 0}}},
                                {{"name", "hip"}, {"translation", {0, 1, 0}}}, {{"name", "other"}}});
  b.doc["scenes"] = json::array({{{"nodes", {0, 1, 2}}}});
  return b;
}

TEST(GltfScene, SkinWithInverseBindMatrices) {
  auto r = importGltf(skinned(true, 1).writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  const MeshData& m = r->meshes[0];
  EXPECT_FALSE(m.skin.rigid);
  ASSERT_EQ(m.skin.joints.size(), 2u);
  EXPECT_EQ(r->skeleton.names[static_cast<std::size_t>(m.skin.joints[0])], "other");
  EXPECT_EQ(r->skeleton.names[static_cast<std::size_t>(m.skin.joints[1])], "hip");
  EXPECT_EQ(m.skin.inverse_bind[1][3], vec4(0, -1, 0, 1));
  EXPECT_EQ(m.skin.bind_shape, mat4(1.0f));  // the mesh node's translation plays no part
  EXPECT_TRUE(r->skeleton.is_joint[static_cast<std::size_t>(m.skin.joints[0])]);
  EXPECT_FALSE(r->skeleton.is_joint[static_cast<std::size_t>(r->skeleton.find("body"))]);
  // Weights renormalised: 0.5 + 0.25 -> 2/3, 1/3.
  EXPECT_NEAR(m.weights[0].x, 2.0f / 3.0f, 1e-6f);
  EXPECT_EQ(m.joints[0].y, 1);
  EXPECT_EQ(m.max_influences, 2);
}

TEST(GltfScene, SkinWithoutInverseBindMatricesIsIdentity) {
  auto r = importGltf(skinned(false, 1).writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  EXPECT_EQ(r->meshes[0].skin.inverse_bind[1], mat4(1.0f));
}

TEST(GltfScene, SecondJointSetAddsInfluencesPastFourArePacked) {
  GltfBuilder b = skinned(true, 2);
  // Set 1: four more influences on vertex 0 (joints 0/1 repeat: merged, 2 distinct joints only),
  // so give vertex 0 distinct joints through a 5-joint skin.
  b.doc["skins"][0]["joints"] = {2, 1, 0, 0, 0};
  b.doc["skins"][0].erase("inverseBindMatrices");
  b.doc["nodes"].push_back({{"name", "j3"}});
  b.doc["nodes"].push_back({{"name", "j4"}});
  b.doc["nodes"].push_back({{"name", "j5"}});
  b.doc["skins"][0]["joints"] = {2, 1, 3, 4, 5};
  b.doc["scenes"][0]["nodes"] = {0, 1, 2, 3, 4, 5};
  const int j1 = b.accessor(std::vector<std::uint8_t>{2, 3, 4, 0, 0, 0, 0, 0, 0, 0, 0, 0}, 5121, "VEC4", 3);
  const int w1 = b.floats({0.2f, 0.1f, 0.05f, 0, 0, 0, 0, 0, 0, 0, 0, 0}, "VEC4");
  b.doc["meshes"][0]["primitives"][0]["attributes"]["JOINTS_1"] = j1;
  b.doc["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_1"] = w1;
  auto r = importGltf(b.writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  const MeshData& m = r->meshes[0];
  // Vertex 0: 0.5 (j0), 0.25 (j1), 0.2 (j2), 0.1 (j3), 0.05 (j4): the 4 largest kept, renormalised.
  EXPECT_EQ(m.max_influences, 4);
  EXPECT_EQ(m.joints[0], u16vec4(0, 1, 2, 3));
  EXPECT_NEAR(m.weights[0].x, 0.5f / 1.05f, 1e-6f);
  EXPECT_NEAR(m.weights[0].w, 0.1f / 1.05f, 1e-6f);
  EXPECT_TRUE(hasWarning(*r, "more than 4 influences"));
}

TEST(GltfScene, TwoSkinsTwoSkinnedMeshes) {
  GltfBuilder b = skinned(true, 1);
  b.doc["skins"].push_back({{"joints", {1}}});
  b.doc["nodes"].push_back({{"name", "body2"}, {"mesh", 0}, {"skin", 1}});
  b.doc["scenes"][0]["nodes"].push_back(3);
  b.doc["meshes"][0]["primitives"][0]["attributes"].erase("JOINTS_0");
  b.doc["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] = b.accessor(std::vector<std::uint8_t>(12, 0), 5121, "VEC4", 3);
  auto r = importGltf(b.writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  ASSERT_EQ(r->meshes.size(), 2u);
  EXPECT_EQ(r->meshes[0].skin.joints.size(), 2u);
  EXPECT_EQ(r->meshes[1].skin.joints.size(), 1u);
}

}  // namespace
}  // namespace ossa::test
