// Animations: channel targets, interpolations (Bezier/Hermite baked), clips.
#include "collada/collada_fixtures.hpp"
#include "collada/collada_test_support.hpp"

namespace ossa::test {
namespace {

std::string floats(const std::string& id, const std::string& values, int count, int stride) {
  return "<source id=\"" + id + "\"><float_array id=\"" + id + "-a\" count=\"" + std::to_string(count * stride) + "\">" + values +
         "</float_array><technique_common><accessor source=\"#" + id + "-a\" count=\"" + std::to_string(count) + "\" stride=\"" +
         std::to_string(stride) + "\"/></technique_common></source>\n";
}
std::string names(const std::string& id, const std::string& values, int count) {
  return "<source id=\"" + id + "\"><Name_array id=\"" + id + "-a\" count=\"" + std::to_string(count) + "\">" + values +
         "</Name_array><technique_common><accessor source=\"#" + id + "-a\" count=\"" + std::to_string(count) + "\" stride=\"1\"/></technique_common></source>\n";
}

struct Sampler {
  std::string id = "a";
  std::string target;
  std::string times;
  std::string values;
  int keys = 2;
  int stride = 1;
  std::string interp;  ///< Name_array text, "" = none
  std::string in_tan, out_tan;
  int tan_stride = 2;
};

std::string animation(const Sampler& s) {
  std::string x = "<animation id=\"" + s.id + "\">" + floats(s.id + "-in", s.times, s.keys, 1) + floats(s.id + "-out", s.values, s.keys, s.stride);
  std::string inputs = "<input semantic=\"INPUT\" source=\"#" + s.id + "-in\"/><input semantic=\"OUTPUT\" source=\"#" + s.id + "-out\"/>";
  if (!s.interp.empty()) {
    x += names(s.id + "-ip", s.interp, s.keys);
    inputs += "<input semantic=\"INTERPOLATION\" source=\"#" + s.id + "-ip\"/>";
  }
  if (!s.in_tan.empty()) {
    x += floats(s.id + "-it", s.in_tan, s.keys, s.tan_stride) + floats(s.id + "-ot", s.out_tan, s.keys, s.tan_stride);
    inputs += "<input semantic=\"IN_TANGENT\" source=\"#" + s.id + "-it\"/><input semantic=\"OUT_TANGENT\" source=\"#" + s.id + "-ot\"/>";
  }
  x += "<sampler id=\"" + s.id + "-s\">" + inputs + "</sampler><channel source=\"#" + s.id + "-s\" target=\"" + s.target + "\"/></animation>\n";
  return x;
}

std::string animDoc(const std::string& transforms, const std::string& animations, const std::string& extra = "",
                    const std::string& asset = "<up_axis>Y_UP</up_axis>") {
  return doc("<library_animations>" + animations + "</library_animations>" + extra +
                 "<library_visual_scenes><visual_scene id=\"s\"><node id=\"n\" sid=\"N\">" + transforms +
                 "</node></visual_scene></library_visual_scenes><scene><instance_visual_scene url=\"#s\"/></scene>",
             asset);
}

const JointTrack& onlyTrack(const ModelAsset& a) {
  EXPECT_EQ(a.clips.size(), 1u);
  EXPECT_EQ(a.clips.at(0).tracks.size(), 1u);
  return a.clips.at(0).tracks.at(0);
}

float angleAboutZ(const quat& q) { return glm::degrees(2.0f * std::atan2(q.z, q.w)); }

TEST(ColladaAnimation, WholeMatrixChannelIsDecomposed) {
  // Key 0: identity; key 1: translate (1,2,3) * rotateZ 90 * scale 2.
  Sampler s{.target = "n/m",
              .times = "0 1",
              .values = "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1  0 -2 0 1 2 0 0 2 0 0 2 3 0 0 0 1",
              .stride = 16};
  auto r = importText(animDoc("<matrix sid=\"m\">1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</matrix>", animation(s)));
  ASSERT_TRUE(r.ok()) << r.error().str();
  const JointTrack& t = onlyTrack(*r);
  EXPECT_EQ(t.name, "N");
  EXPECT_EQ(t.node, 0);
  ASSERT_EQ(t.translation.times, (std::vector<float>{0, 1}));
  EXPECT_NEAR(glm::distance(t.translation.values[1], vec3(1, 2, 3)), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::distance(t.scale.values[1], vec3(2)), 0.0f, 1e-5f);
  EXPECT_NEAR(angleAboutZ(t.rotation.values[1]), 90.0f, 1e-3f);
  EXPECT_EQ(r->clips[0].start, 0.0f);
  EXPECT_EQ(r->clips[0].end, 1.0f);
}

TEST(ColladaAnimation, ElementWiseMatrixChannelsMergeOnUnionOfTimes) {
  // transform(3)(0) is column 3, row 0: the x translation (as 3ds Max writes it).
  Sampler x{.id = "x", .target = "n/transform(3)(0)", .times = "0 1", .values = "0 4"};
  Sampler y{.id = "y", .target = "n/transform(3)(1)", .times = "0.5 2", .values = "1 3", .keys = 2};
  auto r = importText(animDoc("<matrix sid=\"transform\">1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</matrix>", animation(x) + animation(y)));
  ASSERT_TRUE(r.ok()) << r.error().str();
  const JointTrack& t = onlyTrack(*r);
  ASSERT_EQ(t.translation.times, (std::vector<float>{0, 0.5f, 1, 2}));
  EXPECT_NEAR(glm::distance(t.translation.values[1], vec3(2, 1, 0)), 0.0f, 1e-5f);  // x halfway, y first key held
  EXPECT_NEAR(glm::distance(t.translation.values[3], vec3(4, 3, 0)), 0.0f, 1e-5f);
  EXPECT_EQ(r->clips[0].end, 2.0f);
}

TEST(ColladaAnimation, RotateAngleMemberChannel) {
  Sampler s{.target = "n/rotateZ.ANGLE", .times = "0 1 2", .values = "0 90 180", .keys = 3};
  auto r = importText(animDoc("<translate sid=\"translate\">1 0 0</translate><rotate sid=\"rotateZ\">0 0 1 0</rotate><rotate sid=\"rotateY\">0 1 0 0</rotate>",
                              animation(s)));
  ASSERT_TRUE(r.ok()) << r.error().str();
  const JointTrack& t = onlyTrack(*r);
  ASSERT_EQ(t.rotation.values.size(), 3u);
  EXPECT_NEAR(angleAboutZ(t.rotation.values[1]), 90.0f, 1e-3f);
  EXPECT_NEAR(std::abs(angleAboutZ(t.rotation.values[2])), 180.0f, 1e-3f);
  for (std::size_t i = 1; i < t.rotation.values.size(); ++i)
    EXPECT_GE(glm::dot(t.rotation.values[i - 1], t.rotation.values[i]), 0.0f) << "consecutive keys on one hemisphere";
  EXPECT_NEAR(glm::distance(t.translation.values[2], vec3(1, 0, 0)), 0.0f, 1e-5f);  // the rest of the stack is kept
}

TEST(ColladaAnimation, TranslateMemberAndWholeTranslate) {
  Sampler a{.id = "a", .target = "n/translate.Y", .times = "0 1", .values = "0 5"};
  Sampler b{.id = "b", .target = "n/scale", .times = "0 1", .values = "1 1 1 2 3 4", .stride = 3};
  auto r = importText(animDoc("<translate sid=\"translate\">7 0 0</translate><scale sid=\"scale\">1 1 1</scale>", animation(a) + animation(b)));
  ASSERT_TRUE(r.ok()) << r.error().str();
  const JointTrack& t = onlyTrack(*r);
  EXPECT_NEAR(glm::distance(t.translation.values[1], vec3(7, 5, 0)), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::distance(t.scale.values[1], vec3(2, 3, 4)), 0.0f, 1e-5f);
}

TEST(ColladaAnimation, StepInterpolation) {
  Sampler s{.target = "n/t.X", .times = "0 1", .values = "0 1", .interp = "STEP STEP"};
  auto r = importText(animDoc("<translate sid=\"t\">0 0 0</translate>", animation(s)));
  ASSERT_TRUE(r.ok()) << r.error().str();
  const JointTrack& t = onlyTrack(*r);
  EXPECT_EQ(t.translation.interpolation, Interpolation::step);
  EXPECT_EQ(t.translation.times.size(), 2u);
}

TEST(ColladaAnimation, BezierIsEvaluatedAndBaked) {
  // An ease-in-out from 0 to 10 over 1 s; 2D tangents (time, value) with flat handles at 1/3 and 2/3.
  Sampler s{.target = "n/t.X",
              .times = "0 1",
              .values = "0 10",
              .interp = "BEZIER BEZIER",
              .in_tan = "-0.333333 0 0.666667 10",
              .out_tan = "0.333333 0 1.333333 10"};
  ImportOptions o;
  o.bake_rate = 10.0f;
  auto r = importText(animDoc("<translate sid=\"t\">0 0 0</translate>", animation(s)), o);
  ASSERT_TRUE(r.ok()) << r.error().str();
  const JointTrack& t = onlyTrack(*r);
  ASSERT_EQ(t.translation.times.size(), 11u);  // 0, 0.1, ..., 1: original keys kept, dense inside
  EXPECT_EQ(t.translation.times.front(), 0.0f);
  EXPECT_EQ(t.translation.times.back(), 1.0f);
  EXPECT_EQ(t.translation.interpolation, Interpolation::linear);
  // With control x at 1/3 and 2/3, x(s) = s, so the value is the cubic 10 * (3s^2 - 2s^3).
  for (std::size_t i = 0; i < t.translation.times.size(); ++i) {
    float u = t.translation.times[i];
    EXPECT_NEAR(t.translation.values[i].x, 10.0f * (3 * u * u - 2 * u * u * u), 1e-3f) << "t=" << u;
  }
  EXPECT_NEAR(t.translation.values[2].x, 10.0f * (3 * 0.04f - 2 * 0.008f), 1e-3f);  // not the linear 2.0
}

TEST(ColladaAnimation, BezierWithOneDimensionalTangents) {
  // 1D tangents (ColladaMaya 2.x) are slopes per segment: flat tangents (0) at
  // both keys give the same ease-in-out as flat 2D handles.
  Sampler s{.target = "n/t.X",
              .times = "0 1",
              .values = "0 10",
              .interp = "BEZIER BEZIER",
              .in_tan = "0 0",
              .out_tan = "0 0",
              .tan_stride = 1};
  ImportOptions o;
  o.bake_rate = 4.0f;
  auto r = importText(animDoc("<translate sid=\"t\">0 0 0</translate>", animation(s)), o);
  ASSERT_TRUE(r.ok()) << r.error().str();
  const JointTrack& t = onlyTrack(*r);
  ASSERT_EQ(t.translation.times.size(), 5u);
  for (std::size_t i = 0; i < t.translation.times.size(); ++i) {
    float u = t.translation.times[i];
    EXPECT_NEAR(t.translation.values[i].x, 10.0f * (3 * u * u - 2 * u * u * u), 1e-3f) << "t=" << u;
  }
}

TEST(ColladaAnimation, BezierWithUnevenHandlesSolvesForTime) {
  // Handles pulled in time: x(s) is not s, the importer must solve x(s) = t.
  Sampler s{.target = "n/t.X", .times = "0 1", .values = "0 1", .interp = "BEZIER BEZIER", .in_tan = "0 0 1 1"};
  s.out_tan = "0.9 0 2 1";  // out handle of key 0 at (0.9, 0); in handle of key 1 at (1, 1)
  ImportOptions o;
  o.bake_rate = 4.0f;
  auto r = importText(animDoc("<translate sid=\"t\">0 0 0</translate>", animation(s)), o);
  ASSERT_TRUE(r.ok()) << r.error().str();
  const JointTrack& t = onlyTrack(*r);
  ASSERT_EQ(t.translation.times.size(), 5u);
  for (std::size_t i = 0; i < t.translation.times.size(); ++i) {
    float time = t.translation.times[i];
    // Reference: bisection on x(s) = 3(1-s)^2 s 0.9 + 3(1-s) s^2 + s^3, value y(s) = 3(1-s)s^2 + s^3.
    double lo = 0, hi = 1;
    for (int k = 0; k < 60; ++k) {
      double m = (lo + hi) / 2, u = 1 - m;
      double x = 3 * u * u * m * 0.9 + 3 * u * m * m + m * m * m;
      (x < time ? lo : hi) = m;
    }
    double m = (lo + hi) / 2, u = 1 - m;
    EXPECT_NEAR(t.translation.values[i].x, 3 * u * m * m + m * m * m, 1e-3) << "t=" << time;
  }
}

TEST(ColladaAnimation, HermiteIsEvaluated) {
  Sampler s{.target = "n/t.X", .times = "0 1", .values = "0 0", .interp = "HERMITE HERMITE", .in_tan = "0 0", .tan_stride = 1};
  s.out_tan = "4 0";  // leaves 0 with slope 4, arrives at 0 flat
  ImportOptions o;
  o.bake_rate = 2.0f;
  auto r = importText(animDoc("<translate sid=\"t\">0 0 0</translate>", animation(s)), o);
  ASSERT_TRUE(r.ok()) << r.error().str();
  const JointTrack& t = onlyTrack(*r);
  ASSERT_EQ(t.translation.times, (std::vector<float>{0, 0.5f, 1}));
  EXPECT_NEAR(t.translation.values[1].x, 4.0f * (0.125f - 0.5f + 0.5f), 1e-5f);  // h10(0.5) * 4 = 0.5
}

TEST(ColladaAnimation, UnresolvedTargetIsSkippedWithWarning) {
  Sampler s{.target = "ghost/t.X", .times = "0 1", .values = "0 1"};
  auto r = importText(animDoc("<translate sid=\"t\">0 0 0</translate>", animation(s)));
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_TRUE(r->clips.empty());
  EXPECT_TRUE(hasWarning(*r, "'ghost/t.X'")) << ::testing::PrintToString(r->warnings);
}

TEST(ColladaAnimation, NestedAnimationsAndClips) {
  Sampler a{.id = "a", .target = "n/t.X", .times = "0 1", .values = "0 1"};
  Sampler b{.id = "b", .target = "n/t.Y", .times = "2 3", .values = "0 1"};
  std::string anims = "<animation id=\"group\">" + animation(a) + "</animation>" + animation(b);
  std::string clips = "<library_animation_clips><animation_clip id=\"c1\" name=\"first\" start=\"0\" end=\"1\"><instance_animation url=\"#group\"/></animation_clip>"
                      "<animation_clip id=\"c2\" start=\"2\" end=\"3\"><instance_animation url=\"#b\"/></animation_clip></library_animation_clips>";
  auto r = importText(animDoc("<translate sid=\"t\">0 0 0</translate>", anims, clips));
  ASSERT_TRUE(r.ok()) << r.error().str();
  ASSERT_EQ(r->clips.size(), 2u);
  EXPECT_EQ(r->clips[0].name, "first");
  EXPECT_EQ(r->clips[1].name, "c2");
  EXPECT_EQ(r->clips[1].start, 2.0f);
  EXPECT_EQ(r->clips[1].end, 3.0f);
  ASSERT_EQ(r->clips[0].tracks.size(), 1u);
  EXPECT_EQ(r->clips[0].tracks[0].translation.times, (std::vector<float>{0, 1}));
  EXPECT_NEAR(r->clips[1].tracks[0].translation.values[1].y, 1.0f, 1e-6f);
  EXPECT_NEAR(r->clips[1].tracks[0].translation.values[1].x, 0.0f, 1e-6f);  // clip 1's channel is not in clip 2
}

TEST(ColladaAnimation, WithoutClipsOneClipNamedAfterFile) {
  Sampler s{.target = "n/t.X", .times = "0.5 2.5", .values = "0 1"};
  auto path = writeFixture(animDoc("<translate sid=\"t\">0 0 0</translate>", animation(s)), "walker.dae");
  auto r = importFile(path);
  ASSERT_TRUE(r.ok()) << r.error().str();
  ASSERT_EQ(r->clips.size(), 1u);
  EXPECT_EQ(r->clips[0].name, "walker");
  EXPECT_EQ(r->clips[0].start, 0.5f);
  EXPECT_EQ(r->clips[0].end, 2.5f);
}

TEST(ColladaAnimation, NonJointNodeCarryingStaticMeshIsAnimated) {
  auto r = importText(replaced(kBase, "target=\"j1/rz.ANGLE\"", "target=\"libnode/t.Z\""));
  // libnode's translate has no sid in the base: give it one.
  auto r2 = importText(replaced(replaced(kBase, "target=\"j1/rz.ANGLE\"", "target=\"static/t.Z\""), "<node id=\"static\" name=\"static\">",
                                "<node id=\"static\" name=\"static\"><translate sid=\"t\">0 0 0</translate>"));
  ASSERT_TRUE(r2.ok()) << r2.error().str();
  ASSERT_EQ(r2->clips.size(), 1u);
  ASSERT_EQ(r2->clips[0].tracks.size(), 1u);
  EXPECT_EQ(r2->clips[0].tracks[0].node, r2->skeleton.find("static"));
  EXPECT_NEAR(r2->clips[0].tracks[0].translation.values[1].z, 90.0f, 1e-4f);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(hasWarning(*r, "'libnode/t.Z'"));  // no transform with sid "t" there
}

TEST(ColladaAnimation, ZUpKeysAreConverted) {
  Sampler s{.target = "n/t", .times = "0 1", .values = "0 0 0 1 2 3", .stride = 3};
  auto r = importText(animDoc("<translate sid=\"t\">0 0 0</translate>", animation(s), "", "<unit meter=\"0.5\"/><up_axis>Z_UP</up_axis>"));
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_NEAR(glm::distance(onlyTrack(*r).translation.values[1], vec3(0.5f, 1.5f, -1.0f)), 0.0f, 1e-6f);
}

}  // namespace
}  // namespace ossa::test
