// Skin controllers: joints, weights, the 4-influence limit, unweighted
// vertices, IDREF joints, joint resolution, morph sources.
#include "collada/collada_fixtures.hpp"
#include "collada/collada_test_support.hpp"

namespace ossa::test {
namespace {

const MeshData& skinnedMesh(const ModelAsset& a) {
  for (const MeshData& m : a.meshes)
    if (m.skinned()) return m;
  ADD_FAILURE() << "no skinned mesh";
  return a.meshes.front();
}

TEST(ColladaSkin, JointsWeightsAndBindMatrices) {
  auto r = importText(kBase);
  ASSERT_TRUE(r.ok()) << r.error().str();
  const MeshData& m = skinnedMesh(*r);
  const SkeletonData& s = r->skeleton;
  ASSERT_EQ(m.skin.joints.size(), 2u);
  EXPECT_EQ(m.skin.joints[0], s.find("J0"));
  EXPECT_EQ(m.skin.joints[1], s.find("J1"));
  EXPECT_TRUE(s.is_joint[static_cast<std::size_t>(s.find("J1"))]);
  EXPECT_FALSE(s.is_joint[static_cast<std::size_t>(s.find("arm"))]);
  EXPECT_EQ(m.skin.inverse_bind[1], glm::translate(mat4(1.0f), vec3(0, -1, 0)));
  EXPECT_EQ(m.max_influences, 2);
  EXPECT_EQ(m.material, 0);
  for (std::size_t v = 0; v < m.vertexCount(); ++v) {
    float sum = m.weights[v].x + m.weights[v].y + m.weights[v].z + m.weights[v].w;
    EXPECT_NEAR(sum, 1.0f, 1e-6f);
    switch (m.source_index[v]) {
      case 0: case 1: EXPECT_EQ(m.joints[v], u16vec4(0, 0, 0, 0)); EXPECT_EQ(m.weights[v], vec4(1, 0, 0, 0)); break;
      case 2: EXPECT_EQ(m.weights[v], vec4(0.5f, 0.5f, 0, 0)); break;
      case 3: EXPECT_EQ(m.joints[v], u16vec4(1, 0, 0, 0)); break;
    }
  }
  // At rest every vertex sits at its bind-shape position.
  auto skinned = skinPositions(m, modelMatrices(*r));
  for (std::size_t v = 0; v < m.vertexCount(); ++v) EXPECT_NEAR(glm::distance(skinned[v], m.positions[v]), 0.0f, 1e-6f);
}

TEST(ColladaSkin, BindShapeMatrixIsApplied) {
  auto r = importText(replaced(kBase, "<bind_shape_matrix>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1<", "<bind_shape_matrix>1 0 0 5 0 1 0 0 0 0 1 0 0 0 0 1<"));
  ASSERT_TRUE(r.ok()) << r.error().str();
  const MeshData& m = skinnedMesh(*r);
  EXPECT_EQ(m.skin.bind_shape, glm::translate(mat4(1.0f), vec3(5, 0, 0)));
  auto skinned = skinPositions(m, modelMatrices(*r));
  for (std::size_t v = 0; v < m.vertexCount(); ++v) EXPECT_NEAR(glm::distance(skinned[v], m.positions[v] + vec3(5, 0, 0)), 0.0f, 1e-5f);
}

TEST(ColladaSkin, MoreThanFourInfluencesKeepsLargest) {
  std::string text = replaced(kBase, "count=\"2\">J0 J1</Name_array>", "count=\"6\">J0 J1 J0 J1 J0 J1</Name_array>");
  text = replaced(text, "<accessor source=\"#skin-joints-array\" count=\"2\"", "<accessor source=\"#skin-joints-array\" count=\"6\"");
  text = replaced(text, "<float_array id=\"skin-ibm-array\" count=\"32\">1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 1 0 0 0 0 1 0 -1 0 0 1 0 0 0 0 1",
                  "<float_array id=\"skin-ibm-array\" count=\"96\">" + [] {
                    std::string s;
                    for (int i = 0; i < 3; ++i) s += "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 1 0 0 0 0 1 0 -1 0 0 1 0 0 0 0 1 ";
                    return s;
                  }());
  text = replaced(text, "<accessor source=\"#skin-ibm-array\" count=\"2\"", "<accessor source=\"#skin-ibm-array\" count=\"6\"");
  text = replaced(text, "count=\"2\">1 0.5</float_array>", "count=\"6\">0.1 0.2 0.3 0.4 0.5 0.6</float_array>");
  text = replaced(text, "<accessor source=\"#skin-w-array\" count=\"2\"", "<accessor source=\"#skin-w-array\" count=\"6\"");
  // Vertex 2 has 6 influences (joints 0..5 with weights 0.1..0.6).
  text = replaced(text, "<vcount>1 1 2 1</vcount>", "<vcount>1 1 6 1</vcount>");
  text = replaced(text, "<v>0 0 0 0 0 1 1 1 1 0</v>", "<v>0 5 0 5 0 0 1 1 2 2 3 3 4 4 5 5 1 5</v>");
  auto r = importText(text);
  ASSERT_TRUE(r.ok()) << r.error().str();
  const MeshData& m = skinnedMesh(*r);
  EXPECT_EQ(m.max_influences, 4);
  EXPECT_TRUE(hasWarning(*r, "1 vertices have more than 4 influences")) << ::testing::PrintToString(r->warnings);
  for (std::size_t v = 0; v < m.vertexCount(); ++v) {
    if (m.source_index[v] != 2) continue;
    EXPECT_EQ(m.joints[v], u16vec4(5, 4, 3, 2));
    const float sum = 0.6f + 0.5f + 0.4f + 0.3f;
    EXPECT_NEAR(m.weights[v].x, 0.6f / sum, 1e-6f);
    EXPECT_NEAR(m.weights[v].w, 0.3f / sum, 1e-6f);
  }
}

TEST(ColladaSkin, UnweightedVerticesStayAtBindShape) {
  // Vertex 1 has no influence, vertex 3 only a zero weight; the mesh node is offset.
  std::string text = replaced(kBase, "count=\"2\">1 0.5</float_array>", "count=\"3\">1 0.5 0</float_array>");
  text = replaced(text, "<accessor source=\"#skin-w-array\" count=\"2\"", "<accessor source=\"#skin-w-array\" count=\"3\"");
  text = replaced(text, "<vcount>1 1 2 1</vcount>", "<vcount>1 0 2 1</vcount>");
  text = replaced(text, "<v>0 0 0 0 0 1 1 1 1 0</v>", "<v>0 0 0 1 1 1 1 2</v>");
  text = replaced(text, "<node id=\"mesh\" name=\"mesh\">", "<node id=\"mesh\" name=\"mesh\"><translate>3 0 0</translate>");
  auto r = importText(text);
  ASSERT_TRUE(r.ok()) << r.error().str();
  const MeshData& m = skinnedMesh(*r);
  EXPECT_TRUE(hasWarning(*r, "2 vertices have no joint weight")) << ::testing::PrintToString(r->warnings);
  ASSERT_EQ(m.skin.joints.size(), 3u);
  EXPECT_EQ(m.skin.joints[2], r->skeleton.find("mesh"));
  auto skinned = skinPositions(m, modelMatrices(*r));
  for (std::size_t v = 0; v < m.vertexCount(); ++v) {
    EXPECT_NEAR(glm::distance(skinned[v], m.positions[v]), 0.0f, 1e-5f) << "vertex " << m.source_index[v];
    if (m.source_index[v] == 1 || m.source_index[v] == 3) {
      EXPECT_EQ(m.joints[v], u16vec4(2, 0, 0, 0));
    }
  }
}

TEST(ColladaSkin, IdrefJointsResolveById) {
  std::string text = replaced(kBase, "<Name_array id=\"skin-joints-array\" count=\"2\">J0 J1</Name_array>",
                              "<IDREF_array id=\"skin-joints-array\" count=\"2\">j0 j1</IDREF_array>");
  auto r = importText(text);
  ASSERT_TRUE(r.ok()) << r.error().str();
  const MeshData& m = skinnedMesh(*r);
  EXPECT_EQ(m.skin.joints[1], r->skeleton.find("j1"));
  EXPECT_EQ(r->skeleton.names[static_cast<std::size_t>(m.skin.joints[1])], "j1");  // named as the skin names it
}

TEST(ColladaSkin, SidIsSearchedBelowTheSkeletonRoot) {
  // A second skeleton with the same sids comes first in the document; <skeleton> picks ours.
  std::string text = replaced(kBase, "<node id=\"arm\" name=\"arm\">",
                              "<node id=\"decoy\"><node id=\"d0\" sid=\"J0\"><node id=\"d1\" sid=\"J1\"/></node></node>\n<node id=\"arm\" name=\"arm\">");
  auto r = importText(text);
  ASSERT_TRUE(r.ok()) << r.error().str();
  const MeshData& m = skinnedMesh(*r);
  const SkeletonData& s = r->skeleton;
  std::int32_t arm = -1;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.names[i] == "arm") arm = static_cast<std::int32_t>(i);
  ASSERT_GE(arm, 0);
  EXPECT_EQ(s.parents[static_cast<std::size_t>(m.skin.joints[0])], arm);
}

TEST(ColladaSkin, FallsBackToIdThenName) {
  // The skin names joints by id ("j0") and by name ("j1name"), not by sid.
  std::string text = replaced(kBase, ">J0 J1</Name_array>", ">j0 j1name</Name_array>");
  text = replaced(text, "<node id=\"j1\" sid=\"J1\" name=\"j1\"", "<node id=\"j1\" sid=\"J1\" name=\"j1name\"");
  auto r = importText(text);
  ASSERT_TRUE(r.ok()) << r.error().str();
  const MeshData& m = skinnedMesh(*r);
  EXPECT_EQ(m.skin.joints[0], r->skeleton.find("j0"));
  EXPECT_EQ(m.skin.joints[1], r->skeleton.find("j1name"));
}

TEST(ColladaSkin, JointsInLibraryNodes) {
  std::string text = replaced(kBase, "<node id=\"arm\" name=\"arm\"><node id=\"j0\" sid=\"J0\" name=\"j0\" type=\"JOINT\"><translate sid=\"t\">0 0 0</translate>\n"
                                     "<node id=\"j1\" sid=\"J1\" name=\"j1\" type=\"JOINT\"><translate sid=\"t\">0 1 0</translate><rotate sid=\"rz\">0 0 1 0</rotate></node></node></node>",
                              "<node id=\"arm\" name=\"arm\"><instance_node url=\"#j0\"/></node>");
  text = replaced(text, "<library_nodes>", "<library_nodes><node id=\"j0\" sid=\"J0\" name=\"j0\" type=\"JOINT\"><translate sid=\"t\">0 0 0</translate>\n"
                                           "<node id=\"j1\" sid=\"J1\" name=\"j1\" type=\"JOINT\"><translate sid=\"t\">0 1 0</translate><rotate sid=\"rz\">0 0 1 0</rotate></node></node>");
  auto r = importText(text);
  ASSERT_TRUE(r.ok()) << r.error().str();
  const MeshData& m = skinnedMesh(*r);
  EXPECT_GE(m.skin.joints[1], 0);
  EXPECT_EQ(r->skeleton.names[static_cast<std::size_t>(m.skin.joints[1])], "J1");
  EXPECT_EQ(r->clips.size(), 1u);
}

TEST(ColladaSkin, MorphSourceUsesBaseGeometry) {
  std::string text = replaced(kBase, "<controller id=\"skin\"><skin source=\"#quad\">",
                              "<controller id=\"morph\"><morph source=\"#quad\" method=\"NORMALIZED\"><targets/></morph></controller>\n"
                              "<controller id=\"skin\"><skin source=\"#morph\">");
  auto r = importText(text);
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_EQ(skinnedMesh(*r).triangleCount(), 2u);
  EXPECT_TRUE(skinnedMesh(*r).morph_targets.empty());  // <targets/>: the base alone
  EXPECT_FALSE(hasWarning(*r, "morph")) << ::testing::PrintToString(r->warnings);
}

TEST(ColladaSkin, ArmatureAboveSkeletonIsApplied) {
  // The armature node above the skeleton root moves; inverse binds include it.
  std::string text = replaced(kBase, "<node id=\"arm\" name=\"arm\">", "<node id=\"arm\" name=\"arm\"><translate>0 0 2</translate>");
  text = replaced(text, ">1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 1 0 0 0 0 1 0 -1 0 0 1 0 0 0 0 1</float_array>",
                  ">1 0 0 0 0 1 0 0 0 0 1 -2 0 0 0 1 1 0 0 0 0 1 0 -1 0 0 1 -2 0 0 0 1</float_array>");
  auto r = importText(text);
  ASSERT_TRUE(r.ok()) << r.error().str();
  const MeshData& m = skinnedMesh(*r);
  auto skinned = skinPositions(m, modelMatrices(*r));
  for (std::size_t v = 0; v < m.vertexCount(); ++v) EXPECT_NEAR(glm::distance(skinned[v], m.positions[v]), 0.0f, 1e-5f);
}

}  // namespace
}  // namespace ossa::test
