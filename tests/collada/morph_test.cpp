// Morph controllers: both methods, morph alone, skin on morph, nested morphs,
// animated weights, extrapolated weights, and the errors (wrong vertex count,
// a missing target, NaN weights).
#include "collada/collada_fixtures.hpp"
#include "collada/collada_test_support.hpp"
#include "collada/morph_fixture.hpp"
#include "ossa/anim/clip.hpp"
#include "ossa/anim/morph_job.hpp"

namespace ossa::test {
namespace {

/// Morphed positions of mesh 0, by POSITION source index (vertex order of the file).
std::vector<vec3> morphedBySource(const ModelAsset& a, std::vector<float> weights) {
  const MeshData& m = a.meshes.at(0);
  std::vector<vec3> p(m.positions.size()), n(m.normals.size()), out(m.source_positions);
  anim::MorphJob job = anim::MorphJob::forMesh(m);
  job.weights = weights;
  job.out_positions = p;
  job.out_normals = n;
  EXPECT_TRUE(job.run());
  for (std::size_t v = 0; v < p.size(); ++v) out[m.source_index[v]] = p[v];
  return out;
}

void expectNear(vec3 a, vec3 b) {
  EXPECT_NEAR(glm::distance(a, b), 0.0f, 1e-6f) << a.x << " " << a.y << " " << a.z << " vs " << b.x << " " << b.y << " " << b.z;
}

TEST(ColladaMorph, MorphAloneIsARigidMeshWithSparseDeltas) {
  auto r = importText(morphDoc());
  ASSERT_TRUE(r.ok()) << r.error().str();
  ASSERT_EQ(r->meshes.size(), 1u);
  const MeshData& m = r->meshes[0];
  EXPECT_FALSE(m.skinned());
  ASSERT_EQ(r->morph_channels.size(), 2u);
  EXPECT_EQ(r->morph_channels[0].name, "up");
  EXPECT_EQ(r->morph_channels[1].name, "side");
  EXPECT_FLOAT_EQ(r->morph_channels[0].default_weight, 0.5f);
  EXPECT_FLOAT_EQ(r->morph_channels[1].default_weight, 0.25f);
  ASSERT_EQ(m.morph_targets.size(), 2u);
  // "up" moves position 2 only (its normal changes at the neighbours too, the quad bends).
  const MorphTarget& up = m.morph_targets[0];
  std::size_t moved = 0;
  for (std::size_t i = 0; i < up.vertices.size(); ++i) {
    if (glm::length(up.delta_positions[i]) == 0.0f) continue;
    ++moved;
    EXPECT_EQ(m.source_index[up.vertices[i]], 2u);
    expectNear(up.delta_positions[i], vec3(0, 1, 0));
  }
  EXPECT_EQ(moved, 1u);
  EXPECT_LE(up.vertices.size(), m.vertexCount());
  auto p = morphedBySource(*r, {0.5f, 0.25f});
  expectNear(p[0], vec3(0, 0, 0));
  expectNear(p[2], vec3(1, 1.5f, 0));
  expectNear(p[3], vec3(-0.25f, 1, 0));
}

TEST(ColladaMorph, RelativeMethodGivesTheSameDeltas) {
  MorphDocOptions o;
  o.method = "RELATIVE";
  auto r = importText(morphDoc(o));
  ASSERT_TRUE(r.ok()) << r.error().str();
  auto p = morphedBySource(*r, {1.0f, 1.0f});
  expectNear(p[2], vec3(1, 2, 0));
  expectNear(p[3], vec3(-1, 1, 0));
}

TEST(ColladaMorph, UnknownMethodIsAnError) {
  MorphDocOptions o;
  o.method = "ADDITIVE";
  auto r = importText(morphDoc(o));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().str().find("morph method 'ADDITIVE'"), std::string::npos) << r.error().str();
}

TEST(ColladaMorph, SkinOnMorphKeepsTheTargetsAndTheSkin) {
  MorphDocOptions o;
  o.use = "skin";
  auto r = importText(morphDoc(o));
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_FALSE(hasWarning(*r, "morph")) << ::testing::PrintToString(r->warnings);
  const MeshData& m = r->meshes.at(0);
  EXPECT_TRUE(m.skinned());
  EXPECT_EQ(m.morph_targets.size(), 2u);
  auto p = morphedBySource(*r, {0.5f, 0.25f});
  expectNear(p[2], vec3(1, 1.5f, 0));
}

TEST(ColladaMorph, NestedMorphAddsTheOuterTargets) {
  MorphDocOptions o;
  o.use = "nested";
  auto r = importText(morphDoc(o));
  ASSERT_TRUE(r.ok()) << r.error().str();
  ASSERT_EQ(r->morph_channels.size(), 3u);
  EXPECT_EQ(r->morph_channels[2].name, "far");
  auto p = morphedBySource(*r, {1.0f, 0.0f, 0.5f});
  expectNear(p[0], vec3(0, 0, 1.5f));
  expectNear(p[2], vec3(1, 2, 0));
}

TEST(ColladaMorph, WeightsOutsideZeroToOneExtrapolate) {
  MorphDocOptions o;
  o.weights = "2 -1";
  auto r = importText(morphDoc(o));
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_FLOAT_EQ(r->morph_channels[0].default_weight, 2.0f);
  auto p = morphedBySource(*r, {2.0f, -1.0f});
  expectNear(p[2], vec3(1, 3, 0));
  expectNear(p[3], vec3(1, 1, 0));
}

TEST(ColladaMorph, AnimatedWeightsBecomeWeightTracks) {
  MorphDocOptions o;
  o.animations = weightAnimation("a0", "m-weights(0)", "0", "1") + weightAnimation("a1", "m/MORPH_WEIGHT(1)", "1", "0");
  auto r = importText(morphDoc(o));
  ASSERT_TRUE(r.ok()) << r.error().str();
  ASSERT_EQ(r->clips.size(), 1u);
  const ClipData& c = r->clips[0];
  EXPECT_TRUE(c.tracks.empty());
  ASSERT_EQ(c.weight_tracks.size(), 2u);
  EXPECT_EQ(c.weight_tracks[0].channel, 0);
  EXPECT_EQ(c.weight_tracks[0].name, "up");
  EXPECT_EQ(c.weight_tracks[1].channel, 1);
  EXPECT_FLOAT_EQ(c.start, 0.0f);
  EXPECT_FLOAT_EQ(c.end, 1.0f);
  // A clip of weights only binds, and samples.
  auto bound = AnimationClip::bind(c, r->skeleton);
  ASSERT_TRUE(bound.ok()) << bound.error().str();
  std::vector<float> w = {9.0f, 9.0f};
  bound->sampleWeights(0.25f, w);
  EXPECT_FLOAT_EQ(w[0], 0.25f);
  EXPECT_FLOAT_EQ(w[1], 0.75f);
  bound->sampleWeights(5.0f, w);  // clamped at the last key
  EXPECT_FLOAT_EQ(w[0], 1.0f);
}

TEST(ColladaMorph, WeightChannelsByFloatArrayIdAndOutOfRangeIndex) {
  MorphDocOptions o;
  o.animations = weightAnimation("a0", "m-weights-array(1)", "0", "1") + weightAnimation("a1", "m-weights(7)", "0", "1");
  auto r = importText(morphDoc(o));
  ASSERT_TRUE(r.ok()) << r.error().str();
  ASSERT_EQ(r->clips.size(), 1u);
  ASSERT_EQ(r->clips[0].weight_tracks.size(), 1u);
  EXPECT_EQ(r->clips[0].weight_tracks[0].channel, 1);
  EXPECT_TRUE(hasWarning(*r, "m-weights(7)")) << ::testing::PrintToString(r->warnings);
}

TEST(ColladaMorph, WrongVertexCountIsAOneLineError) {
  MorphDocOptions o;
  o.up_positions = "0 0 0 1 0 0 1 2 0";
  std::string text = morphDoc(o);
  text = replaced(text, "<float_array id=\"up-pos-array\" count=\"12\">", "<float_array id=\"up-pos-array\" count=\"9\">");
  text = replaced(text, "<accessor source=\"#up-pos-array\" count=\"4\"", "<accessor source=\"#up-pos-array\" count=\"3\"");
  auto r = importText(text);
  ASSERT_FALSE(r.ok());
  const std::string msg = r.error().str();
  EXPECT_NE(msg.find("morph target 'up' has 3 positions but its base geometry has 4"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

TEST(ColladaMorph, MissingTargetIsAnError) {
  MorphDocOptions o;
  o.targets = "up nowhere";
  auto r = importText(morphDoc(o));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::not_found);
  EXPECT_NE(r.error().str().find("morph target 'nowhere' names no <geometry>"), std::string::npos) << r.error().str();
}

TEST(ColladaMorph, NanWeightIsAnError) {
  MorphDocOptions o;
  o.weights = "NaN 0.25";
  auto r = importText(morphDoc(o));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().str().find("NaN"), std::string::npos) << r.error().str();
}

TEST(ColladaMorph, WeightCountMustMatchTargets) {
  std::string text = replaced(morphDoc(), "<float_array id=\"m-weights-array\" count=\"2\">0.5 0.25</float_array>",
                              "<float_array id=\"m-weights-array\" count=\"1\">0.5</float_array>");
  text = replaced(text, "<accessor source=\"#m-weights-array\" count=\"2\"", "<accessor source=\"#m-weights-array\" count=\"1\"");
  auto r = importText(text);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().str().find("MORPH_WEIGHT has 1 weights for 2 targets"), std::string::npos) << r.error().str();
}

TEST(ColladaMorph, CorpusSkinOnMorphAppliesItsTarget) {
  const std::filesystem::path f = corpusDir() + "/KhronosGroup_COLLADA-CTS/StandardDataSets/collada/library_controllers/controller/morph/skin_on_morph/skin_on_morph.dae";
  if (!std::filesystem::exists(f)) GTEST_SKIP() << "corpus not found: " << f;
  auto r = importFile(f);
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_FALSE(hasWarning(*r, "morph targets are not applied"));
  ASSERT_EQ(r->morph_channels.size(), 1u);
  EXPECT_EQ(r->morph_channels[0].name, "Shape1");
  EXPECT_FLOAT_EQ(r->morph_channels[0].default_weight, 0.5f);
  // Positions 2 and 5 move (unit 0.01): base (-2 0 4) -> target (-4.841475 0 4.142949).
  auto p = morphedBySource(*r, {0.5f});
  expectNear(p[2], vec3(-0.02f - 0.5f * 0.02841475f, 0.0f, 0.04f + 0.5f * 0.00142949f));
  expectNear(p[0], vec3(-0.02f, 0.0f, -0.04f));
}

}  // namespace
}  // namespace ossa::test
