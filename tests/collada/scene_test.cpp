// Scene graph: transform stacks, library nodes, static meshes, deep trees.
#include "collada/collada_fixtures.hpp"
#include "collada/collada_test_support.hpp"

namespace ossa::test {
namespace {

bool near(const mat4& a, const mat4& b, float eps = 1e-5f) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (std::abs(a[c][r] - b[c][r]) > eps) return false;
  return true;
}

std::string sceneDoc(const std::string& nodes, const std::string& asset = "<up_axis>Y_UP</up_axis>") {
  return doc("<library_visual_scenes><visual_scene id=\"s\">" + nodes + "</visual_scene></library_visual_scenes><scene><instance_visual_scene url=\"#s\"/></scene>",
             asset);
}

TEST(ColladaScene, TransformsComposeInDocumentOrder) {
  auto r = importText(sceneDoc("<node id=\"n\"><translate>1 2 3</translate><rotate>0 0 1 90</rotate><scale>2 2 2</scale>"
                               "<matrix>1 0 0 4 0 1 0 0 0 0 1 0 0 0 0 1</matrix></node>"));
  ASSERT_TRUE(r.ok()) << r.error().str();
  mat4 want = glm::translate(mat4(1.0f), vec3(1, 2, 3)) * glm::rotate(mat4(1.0f), glm::radians(90.0f), vec3(0, 0, 1)) *
              glm::scale(mat4(1.0f), vec3(2.0f)) * glm::translate(mat4(1.0f), vec3(4, 0, 0));
  ASSERT_EQ(r->skeleton.size(), 1u);
  EXPECT_TRUE(near(r->skeleton.rest_matrix[0], want));
  EXPECT_TRUE(near(toMatrix(r->skeleton.rest[0]), want));
}

TEST(ColladaScene, LookatAndSkew) {
  auto r = importText(sceneDoc("<node id=\"cam\"><lookat>0 0 5 0 0 0 0 1 0</lookat></node><node id=\"sk\"><skew>0 1 0 0 0 1 0</skew></node>"));
  ASSERT_TRUE(r.ok()) << r.error().str();
  // A camera at z=5 looking at the origin: identity rotation, translation (0,0,5).
  EXPECT_TRUE(near(r->skeleton.rest_matrix[0], glm::translate(mat4(1.0f), vec3(0, 0, 5))));
  EXPECT_TRUE(near(r->skeleton.rest_matrix[1], mat4(1.0f)));  // zero skew angle
}

TEST(ColladaScene, ZUpMatricesAreConverted) {
  auto r = importText(sceneDoc("<node id=\"n\"><translate>1 2 3</translate><rotate>0 0 1 90</rotate></node>", "<unit meter=\"2\"/><up_axis>Z_UP</up_axis>"));
  ASSERT_TRUE(r.ok()) << r.error().str();
  const Trs& t = r->skeleton.rest[0];
  EXPECT_NEAR(glm::distance(t.translation, vec3(2, 6, -4)), 0.0f, 1e-5f);  // (x, z, -y) * 2
  // Rotation about file +Z is rotation about engine +Y.
  quat want = glm::angleAxis(glm::radians(90.0f), vec3(0, 1, 0));
  EXPECT_NEAR(std::abs(glm::dot(t.rotation, want)), 1.0f, 1e-5f);
  EXPECT_NEAR(glm::distance(t.scale, vec3(1)), 0.0f, 1e-5f);
}

TEST(ColladaScene, LibraryNodesAreInstancedEachTime) {
  auto r = importText(doc("<library_nodes><node id=\"ln\" name=\"ln\"><translate>0 1 0</translate><node id=\"leaf\"/></node></library_nodes>"
                          "<library_visual_scenes><visual_scene id=\"s\"><node id=\"a\"><instance_node url=\"#ln\"/></node>"
                          "<node id=\"b\"><instance_node url=\"#ln\"/></node></visual_scene></library_visual_scenes>"));
  ASSERT_TRUE(r.ok()) << r.error().str();
  const SkeletonData& s = r->skeleton;
  ASSERT_EQ(s.size(), 6u);  // a, ln, leaf, b, ln, leaf
  EXPECT_EQ(s.names, (std::vector<std::string>{"a", "ln", "leaf", "b", "ln", "leaf"}));
  EXPECT_EQ(s.parents, (std::vector<std::int32_t>{-1, 0, 1, -1, 3, 4}));
}

TEST(ColladaScene, StaticMeshIsRigidlyBoundToItsNode) {
  auto r = importText(kBase);
  ASSERT_TRUE(r.ok()) << r.error().str();
  const MeshData* rigid = nullptr;
  for (const MeshData& m : r->meshes)
    if (!m.skinned()) rigid = &m;
  ASSERT_NE(rigid, nullptr);
  EXPECT_EQ(rigid->skin.joints, (std::vector<std::int32_t>{r->skeleton.find("static")}));
  EXPECT_EQ(rigid->skin.inverse_bind, (std::vector<mat4>{mat4(1.0f)}));
  EXPECT_EQ(rigid->skin.bind_shape, mat4(1.0f));
  EXPECT_EQ(rigid->max_influences, 1);
  EXPECT_EQ(rigid->normals.size(), rigid->positions.size());
  for (std::size_t v = 0; v < rigid->vertexCount(); ++v) {
    EXPECT_EQ(rigid->joints[v], u16vec4(0));
    EXPECT_EQ(rigid->weights[v], vec4(1, 0, 0, 0));
    EXPECT_NEAR(glm::length(rigid->normals[v]), 1.0f, 1e-5f);  // generated, the quad has none
  }
}

TEST(ColladaScene, NodeNamesPreferSidThenIdThenName) {
  auto r = importText(sceneDoc("<node id=\"i\" sid=\"s\" name=\"n\"/><node id=\"i2\" name=\"n2\"/><node name=\"n3\"/>"));
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_EQ(r->skeleton.names, (std::vector<std::string>{"s", "i2", "n3"}));
}

TEST(ColladaScene, HundredThousandNestedNodesDoNotOverflow) {
  std::string nodes;
  const int depth = 100000;
  nodes.reserve(depth * 40);
  for (int i = 0; i < depth; ++i) nodes += "<node id=\"n" + std::to_string(i) + "\">";
  for (int i = 0; i < depth; ++i) nodes += "</node>";
  auto r = importText(sceneDoc(nodes));
  ASSERT_TRUE(r.ok()) << r.error().str();
  ASSERT_EQ(r->skeleton.size(), static_cast<std::size_t>(depth));
  EXPECT_EQ(r->skeleton.parents.back(), depth - 2);
}

TEST(ColladaScene, NoVisualSceneStillGivesMeshes) {
  std::string text = kBase.substr(0, kBase.find("<library_visual_scenes>")) + "</COLLADA>\n";
  auto r = importText(text);
  ASSERT_TRUE(r.ok()) << r.error().str();
  ASSERT_EQ(r->meshes.size(), 1u);
  EXPECT_TRUE(r->meshes[0].skin.rigid);
  EXPECT_TRUE(hasWarning(*r, "no visual scene"));
}

}  // namespace
}  // namespace ossa::test
