// The bind pose of real skinned files: rest palette and the clips' first keys
// put every vertex where its bind-shape transform says.
#include "collada/collada_test_support.hpp"

namespace ossa::test {
namespace {

struct PoseCase {
  const char* file;
  bool rest_is_bind;       ///< the scene's rest pose is the bind pose
  bool first_key_is_bind;  ///< the clips start in the bind pose
};
void PrintTo(const PoseCase& c, std::ostream* os) { *os << c.file; }

class ColladaBindPose : public ::testing::TestWithParam<PoseCase> {};

// Skinning with the rest pose (or a clip's first keys) puts each vertex at its
// bind-shape position, to 0.1% of the model's size.
TEST_P(ColladaBindPose, MatchesBindShape) {
  const std::string path = corpusDir() + "/" + GetParam().file;
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "corpus not found at " << corpusDir();
  auto r = importFile(path);
  ASSERT_TRUE(r.ok()) << r.error().str();
  for (const MeshData& m : r->meshes) {
    ASSERT_TRUE(m.skinned());
    Aabb box;
    for (const vec3& p : m.positions) box.add(vec3(m.skin.bind_shape * vec4(p, 1.0f)));
    const float tol = 1e-3f * glm::length(box.extent());
    auto check = [&](const std::vector<mat4>& model, const std::string& what) {
      auto skinned = skinPositions(m, model);
      float worst = 0.0f;
      for (std::size_t v = 0; v < skinned.size(); ++v)
        worst = std::max(worst, glm::length(skinned[v] - vec3(m.skin.bind_shape * vec4(m.positions[v], 1.0f))));
      EXPECT_LE(worst, tol) << m.name << " " << what;
    };
    if (GetParam().rest_is_bind) check(modelMatrices(*r), "rest");
    if (GetParam().first_key_is_bind)
      for (const ClipData& c : r->clips) check(modelMatrices(*r, &c, c.start), "clip " + c.name);
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, ColladaBindPose,
                         ::testing::Values(PoseCase{"TheThinMatrix_OpenGL-Animation/Resources/res/model.dae", true, false},
                                           PoseCase{"rdiankov_collada-dom/dom/test/1.4/data/Seymour.dae", false, true},
                                           PoseCase{"assimp_assimp/test/models/Collada/simpleBone.dae", true, false},
                                           PoseCase{"cpvrlab_SLProject/data/models/DAE/SkinnedCube/skinnedcube.dae", true, true},
                                           PoseCase{"gazebosim_gz-common/test/data/walk.dae", true, false},
                                           PoseCase{"assimp_assimp/test/models/Collada/library_animation_clips.dae", true, false}));

// astroBoy's scene pose is not its bind pose (the file is like that): compare
// with positions computed independently from the file (Python, straight from
// the COLLADA skinning formula, Z_UP -> Y_UP, unit 0.0254) at rest and at t = 1/3 s,
// where the clip has a key of its element-wise transform(i)(j) channels.
TEST(ColladaBindPose, AstroBoyMatchesReference) {
  const std::string path = corpusDir() + "/SaschaWillems_Vulkan/data/models/astroboy/astroBoy_walk.dae";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "corpus not found at " << corpusDir();
  auto r = importFile(path);
  ASSERT_TRUE(r.ok()) << r.error().str();
  ASSERT_EQ(r->clips.size(), 1u);
  struct Ref {
    std::uint32_t source;
    vec3 rest, at;
  };
  const Ref refs[] = {{0, {-0.006793f, 0.065304f, 0.011333f}, {-0.012529f, 0.076941f, 0.012411f}},
                      {500, {-0.023845f, 0.013106f, 0.030044f}, {-0.025578f, 0.017578f, -5.4e-05f}},
                      {2000, {-0.01607f, 0.123919f, 0.021004f}, {-0.014676f, 0.137452f, 0.025785f}}};
  auto rest = modelMatrices(*r);
  auto at = modelMatrices(*r, &r->clips[0], 0.333333f);
  for (const Ref& ref : refs) {
    bool seen = false;
    for (const MeshData& m : r->meshes) {
      auto a = skinPositions(m, rest), b = skinPositions(m, at);
      for (std::size_t v = 0; v < m.vertexCount(); ++v) {
        if (m.source_index[v] != ref.source) continue;
        seen = true;
        EXPECT_LT(glm::length(a[v] - ref.rest), 2e-5f) << "source " << ref.source << " rest";
        EXPECT_LT(glm::length(b[v] - ref.at), 2e-5f) << "source " << ref.source << " t=1/3";
      }
    }
    EXPECT_TRUE(seen) << ref.source;
  }
}

}  // namespace
}  // namespace ossa::test
