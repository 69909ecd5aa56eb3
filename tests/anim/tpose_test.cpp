// tposeReference (engine/include/ossa/anim/tpose.hpp).
#include "ossa/anim/tpose.hpp"

#include <gtest/gtest.h>

#include "anim/humanoid_rig.hpp"
#include "ossa/anim/local_to_model_job.hpp"
#include "ossa/anim/retarget.hpp"
#include "ossa/anim/sampling_job.hpp"

namespace ossa {
namespace {

using test::RigNames;

std::vector<mat4> modelOf(const SkeletonData& s, std::span<const Trs> local, std::span<const std::uint8_t> animated = {}) {
  std::vector<mat4> m(s.size());
  EXPECT_TRUE((anim::LocalToModelJob{s.parents, local, s.rest_matrix, animated, mat4(1.0f), m}.run()));
  return m;
}

vec3 segment(const std::vector<mat4>& m, int a, int b) { return glm::normalize(vec3(m[std::size_t(b)][3] - m[std::size_t(a)][3])); }

TEST(TPose, StraightensArmsAndLegsAndKeepsTheRest) {
  SkeletonData s = test::reposedRig(RigNames::vrm, 1.0f, 50.0f);
  s.rest[test::kLForeArm].rotation = test::axisAngle(-30, {0, 1, 0});  // a bent elbow
  s.rest_matrix[test::kLForeArm] = toMatrix(s.rest[test::kLForeArm]);
  s.rest[test::kRLeg].rotation = test::axisAngle(40, {1, 0, 0});  // a bent knee
  s.rest_matrix[test::kRLeg] = toMatrix(s.rest[test::kRLeg]);
  auto map = anim::mapJoints(s, s);
  ASSERT_TRUE(map);
  const std::vector<mat4> rest = modelOf(s, s.rest);
  const std::vector<mat4> t = anim::tposeReference(s, rest, map->bone);
  EXPECT_NEAR(glm::dot(segment(t, test::kLArm, test::kLForeArm), vec3(1, 0, 0)), 1.0f, 1e-5f);
  EXPECT_NEAR(glm::dot(segment(t, test::kLForeArm, test::kLHand), vec3(1, 0, 0)), 1.0f, 1e-5f);
  EXPECT_NEAR(glm::dot(segment(t, test::kRArm, test::kRForeArm), vec3(-1, 0, 0)), 1.0f, 1e-5f);
  EXPECT_NEAR(glm::dot(segment(t, test::kRUpLeg, test::kRLeg), vec3(0, -1, 0)), 1.0f, 1e-5f);
  EXPECT_NEAR(glm::dot(segment(t, test::kRLeg, test::kRFoot), vec3(0, -1, 0)), 1.0f, 1e-5f);
  for (int j : {test::kHips, test::kSpine, test::kChest, test::kNeck, test::kHead})
    EXPECT_LT(glm::length(vec3(t[std::size_t(j)][3] - rest[std::size_t(j)][3])), 1e-6f) << s.names[std::size_t(j)];
  // Bone lengths stay.
  EXPECT_NEAR(glm::length(vec3(t[test::kLHand][3] - t[test::kLForeArm][3])), 0.25f, 1e-5f);
}

TEST(TPose, RetargetedOnTPosedReferencesTheArmsGoWhereTheSourcesWent) {
  // Relative to T-posed references an A-pose target's arms point where a T-pose source's do.
  const SkeletonData src = test::humanoidRig(RigNames::mixamo);
  const SkeletonData dst = test::reposedRig(RigNames::unreal, 1.3f, 40.0f);
  const ClipData clip = test::wholeBodyClip(src);
  auto map = anim::mapJoints(src, dst);
  ASSERT_TRUE(map);
  const std::vector<mat4> ref_s = anim::tposeReference(src, modelOf(src, src.rest), map->source_bone);
  const std::vector<mat4> ref_t = anim::tposeReference(dst, modelOf(dst, dst.rest), map->bone);
  auto out = anim::retargetClip(clip, {&src, ref_s}, {&dst, ref_t}, *map);
  ASSERT_TRUE(out) << out.error().str();
  auto a = AnimationClip::bind(clip, src), b = AnimationClip::bind(*out, dst);
  ASSERT_TRUE(a && b);
  for (float t : {0.0f, 0.5f, 1.0f}) {
    std::vector<Trs> ls(src.size()), lt(dst.size());
    ASSERT_TRUE((anim::SamplingJob{&*a, t, src.rest, ls}.run()));
    ASSERT_TRUE((anim::SamplingJob{&*b, t, dst.rest, lt}.run()));
    const auto ms = modelOf(src, ls, a->animated()), mt = modelOf(dst, lt, b->animated());
    for (auto [from, to] : {std::pair{test::kLArm, test::kLForeArm}, {test::kRForeArm, test::kRHand}, {test::kLUpLeg, test::kLLeg}})
      EXPECT_NEAR(glm::dot(segment(ms, from, to), segment(mt, from, to)), 1.0f, 1e-5f) << dst.names[std::size_t(from)] << " at " << t;
  }
}

}  // namespace
}  // namespace ossa
