#include "ossa/anim/interpolate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "anim/fixtures.hpp"

namespace ossa::anim {
namespace {

// Double-precision textbook slerp (acos/sin), shortest arc.
glm::dquat reference(glm::dquat a, glm::dquat b, double t) {
  double d = glm::dot(a, b);
  if (d < 0) { b = -b; d = -d; }
  if (d > 1.0 - 1e-15) return glm::normalize(a * (1 - t) + b * t);
  const double th = std::acos(d);
  return a * (std::sin((1 - t) * th) / std::sin(th)) + b * (std::sin(t * th) / std::sin(th));
}

TEST(Slerp, Endpoints) {
  const quat a = test::axisAngle(10, {1, 2, 3});
  const quat b = test::axisAngle(130, {-1, 0, 2});
  const quat s0 = slerp(a, b, 0.0f), s1 = slerp(a, b, 1.0f);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(s0[i], a[i], 1e-6f);
    EXPECT_NEAR(s1[i], b[i], 1e-6f);
  }
}

TEST(Slerp, ShortestPath) {
  const quat a(1, 0, 0, 0);
  const quat b = -test::axisAngle(90, {0, 1, 0});  // same rotation, other hemisphere
  const quat h = slerp(a, b, 0.5f);
  EXPECT_NEAR(test::angleBetween(h, test::axisAngle(45, {0, 1, 0})), 0.0f, 1e-3f);
  // Rotating +X by 45 degrees about Y, not by 135 degrees the long way.
  const vec3 v = h * vec3(1, 0, 0);
  EXPECT_NEAR(v.x, std::sqrt(0.5f), 1e-6f);
  EXPECT_NEAR(v.z, -std::sqrt(0.5f), 1e-6f);
}

TEST(Slerp, ConstantAngularSpeedNotNlerp) {
  const quat a(1, 0, 0, 0);
  const quat b = test::axisAngle(170, {0, 0, 1});
  for (float t : {0.1f, 0.25f, 0.5f, 0.8f}) {
    const quat s = slerp(a, b, t);
    EXPECT_NEAR(test::angleBetween(a, s), 170.0f * t, 1e-3f) << t;  // nlerp is off by degrees here
    EXPECT_NEAR(glm::length(s), 1.0f, 1e-6f);
  }
}

TEST(Slerp, MatchesDoubleReference) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1, 1), ut(0, 1);
  float worst = 0;
  for (int i = 0; i < 20000; ++i) {
    const quat a = glm::normalize(quat(u(rng), u(rng), u(rng), u(rng)));
    const quat b = glm::normalize(quat(u(rng), u(rng), u(rng), u(rng)));
    const float t = ut(rng);
    const quat s = slerp(a, b, t);
    const glm::dquat r = reference(glm::dquat(a), glm::dquat(b), t);
    for (int k = 0; k < 4; ++k) worst = std::max(worst, float(std::fabs(double(s[k]) - r[k])));
  }
  EXPECT_LT(worst, 2e-6f);
}

}  // namespace
}  // namespace ossa::anim
