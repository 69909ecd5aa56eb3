// glTF animations: channels, LINEAR / STEP / CUBICSPLINE, morph weights.
#include <gtest/gtest.h>

#include <bit>
#include <random>

#include "gltf_builder.hpp"

namespace ossa::test {
namespace {

GltfBuilder animated(const std::string& path, const std::string& interp, const std::vector<float>& times,
                     const std::vector<float>& values, const std::string& type) {
  GltfBuilder b;
  b.doc["nodes"] = json::array({{{"name", "bone"}}});
  const int in = b.floats(times, "SCALAR");
  const int out = b.floats(values, type);
  b.doc["animations"] = json::array({{{"name", "walk"},
                                      {"samplers", json::array({{{"input", in}, {"output", out}, {"interpolation", interp}}})},
                                      {"channels", json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", path}}}}})}}});
  return b;
}

TEST(GltfAnimation, LinearTranslationClipNamedAfterTheAnimation) {
  auto r = importGltf(animated("translation", "LINEAR", {0.5f, 1.5f}, {0, 0, 0, 1, 2, 3}, "VEC3").writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  ASSERT_EQ(r->clips.size(), 1u);
  const ClipData& c = r->clips[0];
  EXPECT_EQ(c.name, "walk");
  EXPECT_FLOAT_EQ(c.start, 0.5f);
  EXPECT_FLOAT_EQ(c.end, 1.5f);
  ASSERT_EQ(c.tracks.size(), 1u);
  EXPECT_EQ(c.tracks[0].name, "bone");
  EXPECT_EQ(c.tracks[0].translation.values[1], vec3(1, 2, 3));
  EXPECT_EQ(c.tracks[0].translation.interpolation, Interpolation::linear);
  EXPECT_TRUE(c.tracks[0].rotation.empty());
}

TEST(GltfAnimation, StepScaleAndRotationOnOneHemisphere) {
  auto s = importGltf(animated("scale", "STEP", {0, 1}, {1, 1, 1, 2, 2, 2}, "VEC3").writeEmbedded());
  ASSERT_TRUE(s) << errorOf(s);
  EXPECT_EQ(s->clips[0].tracks[0].scale.interpolation, Interpolation::step);
  // Key 1 is key 0 negated (same rotation): stored on the same hemisphere; glTF order x,y,z,w.
  auto r = importGltf(animated("rotation", "LINEAR", {0, 1}, {0, 0, 0, 1, 0, 0, 0, -1}, "VEC4").writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  const Track<quat>& q = r->clips[0].tracks[0].rotation;
  EXPECT_EQ(q.values[0], quat(1, 0, 0, 0));
  EXPECT_EQ(q.values[1], quat(1, 0, 0, 0));
}

TEST(GltfAnimation, RotationKeysAreNormalisedAsGlmDoesBitForBit) {
  // 4n + 3 keys (the importer normalises four at a time, then the rest one by
  // one), unnormalised, some flipping hemisphere: each key must be glm::normalize
  // of the file's quaternion, negated when its dot with the key before is negative.
  std::mt19937 rng(23);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  std::vector<float> times, values;
  for (int i = 0; i < 39; ++i) {
    times.push_back(static_cast<float>(i) / 30.0f);
    for (int k = 0; k < 4; ++k) values.push_back(u(rng));
  }
  auto r = importGltf(animated("rotation", "LINEAR", times, values, "VEC4").writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  const Track<quat>& q = r->clips[0].tracks[0].rotation;
  ASSERT_EQ(q.values.size(), times.size());
  int flips = 0;
  for (std::size_t i = 0; i < times.size(); ++i) {
    quat want = glm::normalize(quat(values[i * 4 + 3], values[i * 4], values[i * 4 + 1], values[i * 4 + 2]));
    if (i > 0 && glm::dot(q.values[i - 1], want) < 0.0f) want = -want, ++flips;
    for (int k = 0; k < 4; ++k)
      ASSERT_EQ(std::bit_cast<std::uint32_t>(q.values[i][k]), std::bit_cast<std::uint32_t>(want[k])) << "key " << i << " component " << k;
  }
  EXPECT_GT(flips, 3);
}

/// The specification's cubic Hermite spline, evaluated directly.
vec3 hermite(vec3 v0, vec3 b0, vec3 a1, vec3 v1, float td, float s) {
  const float s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * v0 + td * (s3 - 2 * s2 + s) * b0 + (-2 * s3 + 3 * s2) * v1 + td * (s3 - s2) * a1;
}

TEST(GltfAnimation, CubicSplineIsBakedToTheSpecFormula) {
  const vec3 a0(9, 9, 9), v0(0, 0, 0), b0(3, 0, -1), a1(-2, 4, 0), v1(1, 2, 3), b1(9, 9, 9);
  const std::vector<float> out{a0.x, a0.y, a0.z, v0.x, v0.y, v0.z, b0.x, b0.y, b0.z, a1.x, a1.y, a1.z, v1.x, v1.y, v1.z, b1.x, b1.y, b1.z};
  ImportOptions o;
  o.bake_rate = 8.0f;
  auto r = importGltf(animated("translation", "CUBICSPLINE", {1.0f, 1.5f}, out, "VEC3").writeEmbedded(), o);
  ASSERT_TRUE(r) << errorOf(r);
  const Track<vec3>& t = r->clips[0].tracks[0].translation;
  ASSERT_EQ(t.times.size(), 5u);  // 0.5 s at 8/s: 4 segments
  EXPECT_EQ(t.values.front(), v0);  // exact at the keys
  EXPECT_EQ(t.values.back(), v1);
  EXPECT_FLOAT_EQ(t.times.back(), 1.5f);
  for (std::size_t k = 1; k + 1 < t.times.size(); ++k) {
    const float s = (t.times[k] - 1.0f) / 0.5f;
    const vec3 want = hermite(v0, b0, a1, v1, 0.5f, s);
    EXPECT_NEAR(t.values[k].x, want.x, 1e-6f);
    EXPECT_NEAR(t.values[k].y, want.y, 1e-6f);
    EXPECT_NEAR(t.values[k].z, want.z, 1e-6f);
  }
  // The tangents matter: a midpoint different from linear interpolation.
  EXPECT_GT(std::abs(t.values[2].x - 0.5f), 0.05f);
}

TEST(GltfAnimation, CubicSplineOverAHugeSpanIsRefusedBeforeBaking) {
  std::vector<float> out(18, 0.0f);
  ImportOptions o;
  o.limits.max_keys = 100000;
  auto r = importGltf(animated("translation", "CUBICSPLINE", {0.0f, 1e9f}, out, "VEC3").writeEmbedded(), o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::limit);
  EXPECT_NE(errorOf(r).find("baked keys"), std::string::npos) << errorOf(r);
}

TEST(GltfAnimation, MorphTargetsWithDefaultAndAnimatedWeights) {
  GltfBuilder b;
  const int pos = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
  const int d0 = b.floats({0, 0, 1, 0, 0, 0, 0, 0, 0}, "VEC3");
  const int d1 = b.floats({0, 0, 0, 0, 0, 0, 0, 0, 2}, "VEC3");
  const int n1 = b.floats({0, 0, 0, 0, 0, 0, 0, 0.5f, 0}, "VEC3");
  b.doc["meshes"] = json::array({{{"weights", {0.25, 0.5}}, {"extras", {{"targetNames", {"smile", "blink"}}}},
                                  {"primitives", json::array({{{"attributes", {{"POSITION", pos}}},
                                                               {"targets", json::array({{{"POSITION", d0}}, {{"POSITION", d1}, {"NORMAL", n1}}})}}})}}});
  b.doc["nodes"] = json::array({{{"name", "face"}, {"mesh", 0}}});
  const int in = b.floats({0, 1}, "SCALAR");
  const int out = b.floats({0, 1, 1, 0}, "SCALAR");
  b.doc["animations"] = json::array({{{"samplers", json::array({{{"input", in}, {"output", out}}})},
                                      {"channels", json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}})}}});
  auto r = importGltf(b.writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  ASSERT_EQ(r->morph_channels.size(), 2u);
  EXPECT_EQ(r->morph_channels[0].name, "smile");
  EXPECT_FLOAT_EQ(r->morph_channels[1].default_weight, 0.5f);
  const MeshData& m = r->meshes[0];
  ASSERT_EQ(m.morph_targets.size(), 2u);
  EXPECT_EQ(m.morph_targets[0].vertices, (std::vector<std::uint32_t>{0}));
  EXPECT_EQ(m.morph_targets[1].vertices, (std::vector<std::uint32_t>{2}));
  EXPECT_EQ(m.morph_targets[1].delta_positions[0], vec3(0, 0, 2));
  EXPECT_EQ(m.morph_targets[1].delta_normals[0], vec3(0, 0.5f, 0));
  ASSERT_EQ(r->clips.size(), 1u);
  EXPECT_EQ(r->clips[0].name, "animation0");
  ASSERT_EQ(r->clips[0].weight_tracks.size(), 2u);
  EXPECT_EQ(r->clips[0].weight_tracks[1].name, "blink");
  EXPECT_EQ(r->clips[0].weight_tracks[0].weights.values, (std::vector<float>{0, 1}));
  EXPECT_EQ(r->clips[0].weight_tracks[1].weights.values, (std::vector<float>{1, 0}));
}

}  // namespace
}  // namespace ossa::test
