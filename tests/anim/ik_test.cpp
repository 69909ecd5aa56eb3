// Two-bone and aim IK (anim/ik.hpp): reach, bone lengths, the bend plane, full extension,
// weight 0 and weight sweeps, and the aim chain's limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "anim/fixtures.hpp"
#include "ossa/anim/ik.hpp"
#include "ossa/anim/local_to_model_job.hpp"

namespace ossa {
namespace {

using anim::IkPose;

/// A leg: hips at (0, 1, 0), thigh 0.45 m down to the knee (slightly bent forward), shin
/// 0.42 m to the ankle, foot 0.15 m forward; plus a spine, neck and head above the hips.
struct Leg {
  SkeletonData skel = test::makeSkeletonData(
      {"hips", "thigh", "knee", "ankle", "toe", "spine", "neck", "head"}, {-1, 0, 1, 2, 3, 0, 5, 6},
      {test::trs({0, 1, 0}), test::trs({0.1f, 0, 0}, test::axisAngle(-10, {1, 0, 0})),
       test::trs({0, -0.45f, 0}, test::axisAngle(20, {1, 0, 0})), test::trs({0, -0.42f, 0}),
       test::trs({0, 0, 0.15f}), test::trs({0, 0.2f, 0}), test::trs({0, 0.4f, 0}), test::trs({0, 0.1f, 0})});
  std::vector<Trs> local = skel.rest;
  std::vector<mat4> model = std::vector<mat4>(skel.size());
  Leg() { composeAll(); }
  void composeAll() {
    anim::LocalToModelJob{skel.parents, local, skel.rest_matrix, {}, mat4(1.0f), model}.run();
  }
  IkPose pose() { return IkPose{skel.parents, local, model}; }
  vec3 at(int j) const { return vec3(model[static_cast<std::size_t>(j)][3]); }
};

float distance(const vec3& a, const vec3& b) { return glm::length(a - b); }

TEST(TwoBoneIK, ReachesAReachableTargetAndKeepsBoneLengths) {
  for (const vec3 target : {vec3(0.1f, 0.3f, 0.2f), vec3(0.3f, 0.4f, -0.1f), vec3(0.1f, 0.2f, 0.0f)}) {
    Leg leg;
    const float thigh = distance(leg.at(1), leg.at(2)), shin = distance(leg.at(2), leg.at(3));
    const float foot = distance(leg.at(3), leg.at(4));
    IkPose pose = leg.pose();
    EXPECT_TRUE(anim::solveTwoBone(pose, 3, target, vec3(0, 0, 1)));
    EXPECT_LT(distance(leg.at(3), target), 1e-5f) << target.x << "," << target.y << "," << target.z;
    EXPECT_NEAR(distance(leg.at(1), leg.at(2)), thigh, 1e-6f);
    EXPECT_NEAR(distance(leg.at(2), leg.at(3)), shin, 1e-6f);
    EXPECT_NEAR(distance(leg.at(3), leg.at(4)), foot, 1e-6f);  // the foot rides along
    // The model matrices the solver kept equal a full composition of the corrected locals.
    const std::vector<mat4> kept = leg.model;
    leg.composeAll();
    for (std::size_t i = 0; i < kept.size(); ++i) EXPECT_LT(distance(vec3(kept[i][3]), vec3(leg.model[i][3])), 1e-6f);
  }
}

TEST(TwoBoneIK, TheMiddleJointLiesInThePlaneOfStartTargetAndPole) {
  for (const vec3 pole : {vec3(0, 0, 1), vec3(1, 0, 1), vec3(-1, 0.2f, 0.3f)}) {
    Leg leg;
    const vec3 target(0.1f, 0.35f, 0.1f);
    IkPose pose = leg.pose();
    anim::solveTwoBone(pose, 3, target, pole);
    const vec3 s = leg.at(1);
    const vec3 normal = glm::normalize(glm::cross(target - s, pole));
    EXPECT_LT(std::abs(glm::dot(leg.at(2) - s, normal)), 1e-5f);
    // And on the pole's side of the start-target line.
    EXPECT_GT(glm::dot(leg.at(2) - s, pole - glm::dot(pole, glm::normalize(target - s)) * glm::normalize(target - s)), 0.0f);
  }
}

TEST(TwoBoneIK, AnUnreachableTargetGivesAStraightChainPointingAtIt) {
  Leg leg;
  const vec3 target(0.6f, -1.5f, 0.8f);
  IkPose pose = leg.pose();
  EXPECT_FALSE(anim::solveTwoBone(pose, 3, target, vec3(0, 0, 1)));
  const vec3 s = leg.at(1), dir = glm::normalize(target - s);
  EXPECT_GT(glm::dot(glm::normalize(leg.at(2) - s), dir), 1.0f - 1e-6f);
  EXPECT_GT(glm::dot(glm::normalize(leg.at(3) - leg.at(2)), dir), 1.0f - 1e-6f);
  EXPECT_NEAR(distance(leg.at(3), s), 0.87f, 1e-5f);
}

TEST(TwoBoneIK, WeightZeroLeavesThePoseBitForBit) {
  Leg leg;
  const std::vector<Trs> local = leg.local;
  const std::vector<mat4> model = leg.model;
  IkPose pose = leg.pose();
  anim::solveTwoBone(pose, 3, vec3(0.3f, 0.4f, 0.2f), vec3(0, 0, 1), 0.0f);
  EXPECT_EQ(std::memcmp(local.data(), leg.local.data(), local.size() * sizeof(Trs)), 0);
  EXPECT_EQ(std::memcmp(model.data(), leg.model.data(), model.size() * sizeof(mat4)), 0);
}

TEST(TwoBoneIK, SweepingTheWeightMovesTheFootContinuously) {
  const vec3 target(0.25f, 0.35f, 0.2f);
  vec3 last(0.0f);
  float largest = 0.0f;
  for (int k = 0; k <= 100; ++k) {
    Leg leg;
    IkPose pose = leg.pose();
    anim::solveTwoBone(pose, 3, target, vec3(0, 0, 1), static_cast<float>(k) / 100.0f);
    if (k > 0) largest = std::max(largest, distance(leg.at(3), last));
    last = leg.at(3);
  }
  EXPECT_LT(distance(last, target), 1e-5f);
  EXPECT_LT(largest, 0.02f);  // the foot travels about 0.3 m over 100 steps: no jump
  EXPECT_GT(largest, 0.0f);
}

TEST(TwoBoneIK, SoftenKeepsTheChainBentNearFullReach) {
  Leg leg;
  const vec3 s = leg.at(1);
  const vec3 target = s + 0.86f * glm::normalize(vec3(0, -1, 0.1f));  // 99 % of the reach
  IkPose pose = leg.pose();
  EXPECT_FALSE(anim::solveTwoBone(pose, 3, target, vec3(0, 0, 1), 1.0f, 0.8f));
  EXPECT_LT(distance(leg.at(3), s), 0.86f);   // softened short of the target
  EXPECT_GT(distance(leg.at(3), s), 0.80f);
}

TEST(TwoBoneIK, RefusesBadInput) {
  quat a, b;
  anim::TwoBoneIKJob job;
  job.start_correction = &a;
  job.mid_correction = &b;
  EXPECT_FALSE(job.validate());  // every joint at the origin: bones of length zero
  job.mid_joint = glm::translate(mat4(1.0f), vec3(0, -1, 0));
  job.end_joint = glm::translate(mat4(1.0f), vec3(0, -2, 0));
  EXPECT_TRUE(job.validate());
  job.target = vec3(std::nanf(""), 0, 0);
  EXPECT_FALSE(job.validate());
  job.target = vec3(0.0f);
  job.weight = 1.5f;
  EXPECT_FALSE(job.validate());
  Leg leg;
  IkPose pose = leg.pose();
  EXPECT_FALSE(anim::solveTwoBone(pose, 1, vec3(0), vec3(0, 0, 1)));   // the thigh has no grandparent
  EXPECT_FALSE(anim::solveTwoBone(pose, 42, vec3(0), vec3(0, 0, 1)));  // out of range
}

/// The head's forward (+Z in its frame) in model space.
vec3 headForward(const Leg& leg) { return glm::normalize(mat3(leg.model[7]) * vec3(0, 0, 1)); }

TEST(AimIK, TheChainTurnsTheHeadToTheTargetWithinItsLimits) {
  const std::vector<std::int32_t> chain{5, 6, 7};
  const std::vector<float> weights{0.3f, 0.5f, 1.0f};
  const vec3 target(2.0f, 1.8f, 1.0f);
  {
    Leg leg;
    IkPose pose = leg.pose();
    const std::vector<float> open{3.0f, 3.0f, 3.0f};
    ASSERT_TRUE(anim::solveAim(pose, {chain, weights, open}, target));
    EXPECT_GT(glm::dot(headForward(leg), glm::normalize(target - leg.at(7))), 1.0f - 1e-5f);
    // No sideways tilt: the head's up stays in the plane of its forward and +Y.
    const vec3 up = mat3(leg.model[7]) * vec3(0, 1, 0);
    EXPECT_LT(std::abs(glm::dot(up, glm::normalize(glm::cross(headForward(leg), vec3(0, 1, 0))))), 1e-4f);
  }
  Leg leg;
  const std::vector<Trs> before = leg.local;
  IkPose pose = leg.pose();
  const std::vector<float> limits{0.1f, 0.15f, 0.2f};
  ASSERT_TRUE(anim::solveAim(pose, {chain, weights, limits}, target));
  for (std::size_t k = 0; k < chain.size(); ++k) {
    const auto j = static_cast<std::size_t>(chain[k]);
    EXPECT_LE(glm::radians(test::angleBetween(before[j].rotation, leg.local[j].rotation)), limits[k] + 1e-4f);
  }
  EXPECT_LT(glm::dot(headForward(leg), glm::normalize(target - leg.at(7))), 0.99f);  // the limits stop it short
}

TEST(AimIK, WeightZeroAndNotAChain) {
  Leg leg;
  const std::vector<Trs> before = leg.local;
  IkPose pose = leg.pose();
  const std::vector<std::int32_t> chain{5, 6, 7};
  const std::vector<float> zero{0.0f, 0.0f, 0.0f}, open{3.0f, 3.0f, 3.0f};
  ASSERT_TRUE(anim::solveAim(pose, {chain, zero, open}, vec3(2, 2, 2)));
  EXPECT_EQ(std::memcmp(before.data(), leg.local.data(), before.size() * sizeof(Trs)), 0);
  const std::vector<std::int32_t> broken{5, 3, 7};  // the ankle is no ancestor of the head
  EXPECT_FALSE(anim::solveAim(pose, {broken, open, open}, vec3(2, 2, 2)));
  EXPECT_FALSE(anim::isChain(leg.skel.parents, broken));
  EXPECT_TRUE(anim::isChain(leg.skel.parents, chain));
}

}  // namespace
}  // namespace ossa

namespace ossa {
namespace {

// With IkPose::dirty the descendants are composed once, by flush(): the same pose as composing
// them after every correction.
TEST(IkPose, DeferredCompositionGivesTheSamePose) {
  Leg now, later;
  std::vector<std::uint8_t> dirty(later.skel.size(), 0);
  anim::IkPose a = now.pose();
  anim::IkPose b{later.skel.parents, later.local, later.model, mat4(1.0f), dirty};
  const std::vector<std::int32_t> chain{5, 6, 7};
  const std::vector<float> weights{0.3f, 0.5f, 1.0f}, limits{1.0f, 1.0f, 1.0f};
  for (anim::IkPose* p : {&a, &b}) {
    anim::solveTwoBone(*p, 3, vec3(0.2f, 0.3f, 0.2f), vec3(0, 0, 1));
    p->translate(0, vec3(0.0f, -0.05f, 0.0f));
    anim::solveTwoBone(*p, 3, vec3(0.1f, 0.2f, 0.1f), vec3(0, 0, 1));
    anim::solveAim(*p, {chain, weights, limits}, vec3(2.0f, 1.5f, 1.0f));
  }
  b.flush();
  for (std::size_t i = 0; i < now.model.size(); ++i)
    for (int c = 0; c < 4; ++c) EXPECT_LT(glm::length(now.model[i][c] - later.model[i][c]), 1e-5f) << i << "," << c;
  EXPECT_EQ(std::count(dirty.begin(), dirty.end(), std::uint8_t{1}), 0) << "flush clears the marks";
}

}  // namespace
}  // namespace ossa

namespace ossa {
namespace {

// With IkPose::original as well, flush() moves each changed joint's subtree with it instead of
// composing it: the same pose as composing after every correction, whatever the scratch held.
TEST(IkPose, MovedSubtreesGiveTheSamePose) {
  Leg now, later;
  std::vector<std::uint8_t> dirty(later.skel.size(), 0);
  std::vector<mat4> original(later.skel.size(), mat4(7.0f));  // contents do not matter
  anim::IkPose a = now.pose();
  anim::IkPose b{later.skel.parents, later.local, later.model, mat4(1.0f), dirty, original};
  const std::vector<std::int32_t> chain{5, 6, 7};
  const std::vector<float> weights{0.3f, 0.5f, 1.0f}, limits{1.0f, 1.0f, 1.0f};
  for (anim::IkPose* p : {&a, &b}) {
    anim::solveAim(*p, {chain, weights, limits}, vec3(2.0f, 1.5f, 1.0f));  // marks the neck's subtree
    anim::solveTwoBone(*p, 3, vec3(0.2f, 0.3f, 0.2f), vec3(0, 0, 1));
    p->translate(0, vec3(0.0f, -0.05f, 0.02f));  // the root: every joint below moves
    anim::solveTwoBone(*p, 3, vec3(0.1f, 0.2f, 0.1f), vec3(0, 0, 1));
    p->apply(4, glm::angleAxis(0.3f, vec3(1, 0, 0)));  // the toe, below the leg's end
  }
  const std::vector<mat4> before_flush = later.model;
  b.flush();
  bool moved = false;
  for (std::size_t i = 0; i < now.model.size(); ++i) {
    for (int c = 0; c < 4; ++c) EXPECT_LT(glm::length(now.model[i][c] - later.model[i][c]), 1e-5f) << i << "," << c;
    moved = moved || before_flush[i] != later.model[i];
  }
  EXPECT_TRUE(moved) << "flush had subtrees to move";
  EXPECT_EQ(std::count(dirty.begin(), dirty.end(), std::uint8_t{0}), static_cast<std::ptrdiff_t>(dirty.size()))
      << "flush clears the marks";
  // A second round on the same scratch (the marks cleared, `original` left as it is).
  a.apply(6, glm::angleAxis(-0.2f, vec3(0, 1, 0)));
  b.apply(6, glm::angleAxis(-0.2f, vec3(0, 1, 0)));
  b.flush();
  for (std::size_t i = 0; i < now.model.size(); ++i)
    for (int c = 0; c < 4; ++c) EXPECT_LT(glm::length(now.model[i][c] - later.model[i][c]), 1e-5f) << i << "," << c;
}

}  // namespace
}  // namespace ossa

namespace ossa {
namespace {

// With marks the solvers leave the joints they correct stale; refresh() composes what is read:
// the same matrices as solving without marks, and the target reached.
TEST(IkPose, RefreshAfterASolveGivesTheComposedPose) {
  Leg now, later;
  std::vector<std::uint8_t> dirty(later.skel.size(), 0);
  std::vector<mat4> original(later.skel.size());
  anim::IkPose a = now.pose();
  anim::IkPose b{later.skel.parents, later.local, later.model, mat4(1.0f), dirty, original};
  const vec3 target(0.15f, 0.3f, 0.2f);
  for (anim::IkPose* p : {&a, &b}) EXPECT_TRUE(anim::solveTwoBone(*p, 3, target, vec3(0, 0, 1)));
  EXPECT_NE(dirty[1] & dirty[2], 0) << "the thigh and the knee are marked";
  b.refresh(4);  // the toe, below the solved chain
  EXPECT_LT(distance(later.at(3), target), 1e-5f);
  for (int j : {1, 2, 3, 4})
    for (int c = 0; c < 4; ++c) EXPECT_LT(glm::length(now.model[j][c] - later.model[j][c]), 1e-6f) << j << "," << c;
  b.flush();
}

/// The angle of the turn from `a` to `b` (radians).
float turnAngle(const quat& a, const quat& b) { return glm::radians(test::angleBetween(a, b)); }

// A weighted aim turns by the weight times the full turn: within 120 degrees through slerp's
// polynomial weights, beyond them through slerp() itself.
TEST(AimIK, AWeightTakesThatShareOfTheTurn) {
  const std::vector<std::int32_t> head{7};
  const std::vector<float> open{3.14159265f};
  for (const vec3 target : {vec3(1.0f, 1.9f, 1.0f), vec3(-0.3f, 1.6f, -2.0f)}) {  // about 45 and 160 degrees
    Leg full;
    const quat rest = full.local[7].rotation;
    IkPose pf = full.pose();
    const std::vector<float> one{1.0f};
    ASSERT_TRUE(anim::solveAim(pf, {head, one, open}, target));
    const float whole = turnAngle(rest, full.local[7].rotation);
    for (const float w : {0.3f, 0.5f, 0.8f}) {
      Leg part;
      IkPose pp = part.pose();
      const std::vector<float> weight{w};
      ASSERT_TRUE(anim::solveAim(pp, {head, weight, open}, target));
      EXPECT_NEAR(turnAngle(rest, part.local[7].rotation), w * whole, 2e-5f) << w << " of " << whole;
      // On the same arc: the rest of the way is the full turn's remainder.
      EXPECT_NEAR(turnAngle(part.local[7].rotation, full.local[7].rotation), (1.0f - w) * whole, 2e-5f);
    }
  }
}

}  // namespace
}  // namespace ossa

namespace ossa {
namespace {

// flush()'s moved subtrees under non-uniform scale and shear: each delta is taken through
// its joint's 3x3 inverse, so the moved joints match composing them from their parents.
TEST(IkPose, MovedSubtreesUnderScaleMatchComposing) {
  Leg now, later;
  for (Leg* l : {&now, &later}) {
    l->local[1].scale = vec3(1.2f, 0.8f, 1.1f);
    l->local[2].scale = vec3(0.9f, 1.3f, 0.7f);
    l->local[5].scale = vec3(0.75f, 1.25f, 1.5f);
    l->composeAll();
  }
  std::vector<std::uint8_t> dirty(later.skel.size(), 0);
  std::vector<mat4> original(later.skel.size());
  anim::IkPose b{later.skel.parents, later.local, later.model, mat4(1.0f), dirty, original};
  b.apply(1, glm::angleAxis(0.4f, glm::normalize(vec3(1, 0.3f, 0))));
  b.apply(2, glm::angleAxis(-0.7f, vec3(0, 0, 1)));
  b.apply(5, glm::angleAxis(0.25f, glm::normalize(vec3(0.2f, 1, 0.5f))));
  const std::vector<mat4> before_flush = later.model;
  b.flush();
  now.local = later.local;
  now.composeAll();
  for (std::size_t i = 0; i < now.model.size(); ++i)
    for (int c = 0; c < 4; ++c) EXPECT_LT(glm::length(now.model[i][c] - later.model[i][c]), 1e-6f) << i << "," << c;
  for (int moved : {3, 4, 7}) EXPECT_NE(before_flush[static_cast<std::size_t>(moved)], later.model[static_cast<std::size_t>(moved)]);
}

/// The model-space turn of a joint between two of its matrices (scale divided out).
quat modelTurn(const mat4& before, const mat4& after) {
  const auto rotation = [](const mat4& m) {
    return glm::normalize(glm::quat_cast(mat3(glm::normalize(vec3(m[0])), glm::normalize(vec3(m[1])), glm::normalize(vec3(m[2])))));
  };
  return rotation(after) * glm::inverse(rotation(before));
}

// The joints below the tip share one turn: the same axis, each its weight's share of what the
// joints before it left (open limits), and the tip still looks at the target.
TEST(AimIK, TheJointsBelowTheTipShareOneTurnByTheirWeights) {
  Leg leg;
  const std::vector<mat4> before = leg.model;
  IkPose pose = leg.pose();
  const std::vector<std::int32_t> chain{5, 6, 7};
  const std::vector<float> weights{0.3f, 0.5f, 1.0f}, open{3.0f, 3.0f, 3.0f};
  const vec3 target(1.5f, 2.2f, 1.2f);
  ASSERT_TRUE(anim::solveAim(pose, {chain, weights, open}, target));
  const quat spine = modelTurn(before[5], leg.model[5]);
  const quat neck = modelTurn(before[6], leg.model[6]) * glm::inverse(spine);  // the neck's own turn
  const float a0 = glm::angle(spine), a1 = glm::angle(neck);
  ASSERT_GT(a0, 0.05f);
  EXPECT_NEAR(a1 / a0, 0.5f * (1.0f - 0.3f) / 0.3f, 1e-3f);  // 0.5 of the 0.7 left, over 0.3
  EXPECT_GT(std::abs(glm::dot(glm::axis(spine), glm::axis(neck))), 1.0f - 1e-5f);
  EXPECT_GT(glm::dot(headForward(leg), glm::normalize(target - leg.at(7))), 1.0f - 1e-5f);
}

}  // namespace
}  // namespace ossa
