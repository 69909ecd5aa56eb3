// BlendJob, LocalToModelJob, PaletteJob against hand-computed values.
#include "ossa/anim/blend_job.hpp"
#include "ossa/anim/interpolate.hpp"
#include "ossa/anim/local_to_model_job.hpp"
#include "ossa/anim/palette_job.hpp"

#include <gtest/gtest.h>

#include "anim/fixtures.hpp"

namespace ossa::anim {
namespace {

using test::axisAngle;
using test::trs;

void expectMatNear(const mat4& a, const mat4& b, float eps = 1e-6f) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(a[c][r], b[c][r], eps) << "col " << c << " row " << r;
}

TEST(Blend, EndpointsAreThePurePoses) {
  const std::vector<Trs> a = {trs({1, 2, 3}, axisAngle(20, {1, 0, 0}), vec3(1)), trs({0, 0, 0})};
  const std::vector<Trs> b = {trs({-1, 0, 5}, axisAngle(-70, {0, 1, 1}), vec3(2)), trs({4, 4, 4})};
  std::vector<Trs> out(2);
  ASSERT_TRUE((BlendJob{a, b, 0.0f, out}.run()));
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(out[i].translation, a[i].translation);
    EXPECT_EQ(out[i].rotation, a[i].rotation);
    EXPECT_EQ(out[i].scale, a[i].scale);
  }
  ASSERT_TRUE((BlendJob{a, b, 1.0f, out}.run()));
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(out[i].translation, b[i].translation);
    EXPECT_EQ(out[i].rotation, b[i].rotation);
  }
  ASSERT_TRUE((BlendJob{a, b, 0.5f, out}.run()));
  EXPECT_EQ(out[0].translation, vec3(0, 1, 4));
  EXPECT_EQ(out[0].scale, vec3(1.5f));
  const quat mid = slerp(a[0].rotation, b[0].rotation, 0.5f);
  EXPECT_NEAR(test::angleBetween(out[0].rotation, mid), 0.0f, 1e-4f);
  EXPECT_FALSE((BlendJob{a, b, 1.5f, out}.validate()));
}

TEST(LocalToModel, ThreeJointChainByHand) {
  // root: T(1,0,0) Rz(90); mid: T(0,2,0) S(2); tip: T(1,0,0).
  const std::vector<std::int32_t> parents = {-1, 0, 1};
  const std::vector<Trs> local = {trs({1, 0, 0}, axisAngle(90, {0, 0, 1})), trs({0, 2, 0}, quat(1, 0, 0, 0), vec3(2)),
                                  trs({1, 0, 0})};
  const std::vector<mat4> rest(3, mat4(1.0f));
  std::vector<mat4> model(3);
  ASSERT_TRUE((LocalToModelJob{parents, local, rest, {}, mat4(1.0f), model}.run()));
  // Rz(90): x -> y, y -> -x. Columns written out by hand.
  const mat4 m0(vec4(0, 1, 0, 0), vec4(-1, 0, 0, 0), vec4(0, 0, 1, 0), vec4(1, 0, 0, 1));
  const mat4 m1(vec4(0, 2, 0, 0), vec4(-2, 0, 0, 0), vec4(0, 0, 2, 0), vec4(-1, 0, 0, 1));
  const mat4 m2(vec4(0, 2, 0, 0), vec4(-2, 0, 0, 0), vec4(0, 0, 2, 0), vec4(-1, 2, 0, 1));
  expectMatNear(model[0], m0);
  expectMatNear(model[1], m1);
  expectMatNear(model[2], m2);
  // A root matrix moves everything.
  ASSERT_TRUE((LocalToModelJob{parents, local, rest, {}, glm::translate(mat4(1), vec3(0, 0, 5)), model}.run()));
  expectMatNear(model[2], glm::translate(mat4(1), vec3(0, 0, 5)) * m2);
}

TEST(LocalToModel, UnanimatedJointsUseTheExactRestMatrix) {
  mat4 shear(1.0f);
  shear[1][0] = 0.5f;  // x += 0.5 y: no TRS holds this
  const std::vector<std::int32_t> parents = {-1, 0};
  const std::vector<Trs> local = {trs({0, 0, 0}), trs({0, 1, 0})};
  const std::vector<mat4> rest = {shear, glm::translate(mat4(1), vec3(0, 1, 0))};
  const std::vector<std::uint8_t> animated = {0, 1};
  std::vector<mat4> model(2);
  ASSERT_TRUE((LocalToModelJob{parents, local, rest, animated, mat4(1.0f), model}.run()));
  EXPECT_EQ(model[0], shear);
  EXPECT_EQ(model[1], shear * glm::translate(mat4(1), vec3(0, 1, 0)));
  const std::vector<std::int32_t> bad = {-1, 1};
  EXPECT_FALSE((LocalToModelJob{bad, local, rest, animated, mat4(1.0f), model}.validate()));
}

TEST(Palette, ModelTimesInverseBindTimesBindShape) {
  const std::vector<mat4> model = {glm::translate(mat4(1), vec3(1, 0, 0)), glm::scale(mat4(1), vec3(2))};
  SkinData skin;
  skin.joints = {1, 0};
  skin.inverse_bind = {glm::translate(mat4(1), vec3(0, -1, 0)), mat4(1)};
  skin.bind_shape = glm::translate(mat4(1), vec3(0, 0, 3));
  std::vector<mat4> palette(2);
  ASSERT_TRUE((PaletteJob{model, &skin, palette}.run()));
  EXPECT_EQ(palette[0], model[1] * skin.inverse_bind[0] * skin.bind_shape);
  EXPECT_EQ(palette[1], model[0] * skin.bind_shape);
  EXPECT_EQ(vec3(palette[0] * vec4(0, 1, 0, 1)), vec3(0, 0, 6));
  skin.joints = {1, 2};
  EXPECT_FALSE((PaletteJob{model, &skin, palette}.validate()));
}

}  // namespace
}  // namespace ossa::anim
