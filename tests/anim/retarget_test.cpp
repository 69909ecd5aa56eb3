// retargetClip and referencePose (engine/include/ossa/anim/retarget.hpp).
#include "ossa/anim/retarget.hpp"

#include <gtest/gtest.h>


#include "anim/humanoid_rig.hpp"
#include "ossa/anim/clip.hpp"
#include "ossa/anim/local_to_model_job.hpp"
#include "ossa/anim/sampling_job.hpp"

namespace ossa {
namespace {

using anim::JointMap;
using anim::RetargetSkeleton;
using test::RigNames;

/// Model-space rotation (product of the locals) and position of every node.
struct Pose {
  std::vector<quat> rotation;
  std::vector<vec3> position;
};

Pose poseOf(const SkeletonData& s, std::span<const Trs> local, std::span<const std::uint8_t> animated) {
  std::vector<mat4> model(s.size());
  EXPECT_TRUE((anim::LocalToModelJob{s.parents, local, s.rest_matrix, animated, mat4(1.0f), model}.run()));
  Pose p;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::int32_t parent = s.parents[i];
    p.rotation.push_back((parent < 0 ? quat(1, 0, 0, 0) : p.rotation[std::size_t(parent)]) * local[i].rotation);
    p.position.push_back(vec3(model[i][3]));
  }
  return p;
}

std::vector<Trs> localAt(const AnimationClip& clip, const SkeletonData& s, float t) {
  std::vector<Trs> local(s.size());
  EXPECT_TRUE((anim::SamplingJob{&clip, t, s.rest, local}.run()));
  return local;
}

/// Angle in degrees between two rotations, from the sine (precise near 0, unlike acos).
float degreesBetween(quat a, quat b) {
  const quat d = glm::normalize(a) * glm::conjugate(glm::normalize(b));
  return glm::degrees(2.0f * std::asin(std::min(1.0f, glm::length(vec3(d.x, d.y, d.z)))));
}

AnimationClip bound(const ClipData& c, const SkeletonData& s) {
  auto b = AnimationClip::bind(c, s);
  EXPECT_TRUE(b) << b.error().str();
  return std::move(b).value();
}

ClipData retarget(const ClipData& c, const SkeletonData& from, const SkeletonData& to) {
  auto map = anim::mapJoints(from, to);
  EXPECT_TRUE(map) << map.error().str();
  auto r = anim::retargetClip(c, RetargetSkeleton{&from, {}}, RetargetSkeleton{&to, {}}, *map);
  EXPECT_TRUE(r) << r.error().str();
  return r ? std::move(r).value() : ClipData{};
}

TEST(Retarget, OntoItsOwnSkeletonEqualsTheOriginal) {
  const SkeletonData s = test::humanoidRig();
  const ClipData clip = test::wholeBodyClip(s);
  const ClipData same = retarget(clip, s, s);
  const AnimationClip a = bound(clip, s), b = bound(same, s);
  float worst_r = 0, worst_t = 0;
  for (float t : {0.0f, 0.1f, 0.25f, 0.4f, 0.5f, 0.77f, 1.0f}) {
    const auto la = localAt(a, s, t), lb = localAt(b, s, t);
    for (std::size_t j = 0; j < s.size(); ++j) {
      const quat d = la[j].rotation * glm::conjugate(lb[j].rotation);
      worst_r = std::max(worst_r, 2.0f * std::asin(std::min(1.0f, glm::length(vec3(d.x, d.y, d.z)))));
      worst_t = std::max(worst_t, glm::length(la[j].translation - lb[j].translation));
      EXPECT_EQ(la[j].scale, lb[j].scale);
    }
  }
  EXPECT_LE(worst_r, 1e-6f) << "radians";
  EXPECT_LE(worst_t, 1e-6f) << "metres";
  EXPECT_TRUE(b.keyGrid()) << "a baked clip plays as a key grid, at the cost of any keyed clip";
}

TEST(Retarget, IdentityMapGivesTheSameClipAsTheNameMap) {
  const SkeletonData s = test::humanoidRig(RigNames::custom);
  const ClipData clip = test::wholeBodyClip(s);
  auto r = anim::retargetClip(clip, {&s, {}}, {&s, {}}, JointMap::identity(s));
  ASSERT_TRUE(r) << r.error().str();
  const ClipData by_name = retarget(clip, s, s);
  ASSERT_EQ(r->tracks.size(), by_name.tracks.size());
  for (std::size_t j = 0; j < r->tracks.size(); ++j) EXPECT_EQ(r->tracks[j].rotation.values, by_name.tracks[j].rotation.values);
}

// A copy with every bone x1.3, the arms 40 degrees down in the rest pose and Unreal's names.
TEST(Retarget, ScaledAPoseCopyFollowsTheSourceRelativeToItsRest) {
  const SkeletonData src = test::humanoidRig(RigNames::mixamo);
  const SkeletonData dst = test::reposedRig(RigNames::unreal, 1.3f, 40.0f);
  const ClipData clip = test::wholeBodyClip(src);
  const ClipData out = retarget(clip, src, dst);
  ASSERT_EQ(out.tracks.size(), dst.size()) << "every joint of the copy is mapped";
  const AnimationClip a = bound(clip, src), b = bound(out, dst);
  const Pose rest_s = poseOf(src, src.rest, {}), rest_t = poseOf(dst, dst.rest, {});
  for (float t : {0.0f, 0.25f, 0.5f, 0.75f, 1.0f}) {  // the key times: exact there
    const Pose ps = poseOf(src, localAt(a, src, t), a.animated()), pt = poseOf(dst, localAt(b, dst, t), b.animated());
    for (std::size_t j = 0; j < dst.size(); ++j) {
      const quat ds = ps.rotation[j] * glm::conjugate(rest_s.rotation[j]);
      const quat dt = pt.rotation[j] * glm::conjugate(rest_t.rotation[j]);
      EXPECT_LT(degreesBetween(ds, dt), 1e-3f) << dst.names[j] << " at " << t << ": world rotation relative to rest";
      if (dst.parents[j] >= 0) {
        const float len = glm::length(pt.position[j] - pt.position[std::size_t(dst.parents[j])]);
        EXPECT_NEAR(len, glm::length(dst.rest[j].translation), 1e-5f) << dst.names[j] << ": the target's bone length";
      }
    }
    // The hips: the source's offset from its rest, x1.3 (the hip heights are 1 and 1.3 m).
    const vec3 want = rest_t.position[test::kHips] + 1.3f * (ps.position[test::kHips] - rest_s.position[test::kHips]);
    EXPECT_NEAR(glm::length(pt.position[test::kHips] - want), 0.0f, 1e-5f) << "at " << t;
    EXPECT_NEAR(pt.position[test::kHips].y, 1.3f * ps.position[test::kHips].y, 1e-5f) << "hip height ratio at " << t;
  }
}

TEST(Retarget, IkPutsFeetAndHandsWhereTheSourcesWentScaled) {
  // The A-pose copy: transferred relative to the bind poses its hands end up elsewhere
  // than the source's (scaled); --retarget-ik puts them, and the feet, there when the
  // limb can reach (the goal within [|a - b|, a + b] of its start joint).
  const SkeletonData src = test::humanoidRig(RigNames::mixamo);
  SkeletonData dst = test::reposedRig(RigNames::unreal, 1.3f, 40.0f);
  const ClipData clip = test::wholeBodyClip(src);
  auto map = anim::mapJoints(src, dst);
  ASSERT_TRUE(map);
  anim::RetargetOptions ik;
  ik.ik = true;
  auto out = anim::retargetClip(clip, {&src, {}}, {&dst, {}}, *map, ik);
  ASSERT_TRUE(out) << out.error().str();
  const AnimationClip a = bound(clip, src), b = bound(*out, dst);
  const Pose rest_s = poseOf(src, src.rest, {}), rest_t = poseOf(dst, dst.rest, {});
  int reached = 0;
  for (float t : {0.0f, 0.25f, 0.5f, 0.75f, 1.0f}) {
    const Pose ps = poseOf(src, localAt(a, src, t), a.animated()), pt = poseOf(dst, localAt(b, dst, t), b.animated());
    for (int j : {test::kLFoot, test::kRFoot, test::kLHand, test::kRHand}) {
      const auto i = std::size_t(j), mid = std::size_t(dst.parents[i]), start = std::size_t(dst.parents[mid]);
      const vec3 goal = rest_t.position[i] + 1.3f * (ps.position[i] - rest_s.position[i]);
      const float la = glm::length(dst.rest[mid].translation), lb = glm::length(dst.rest[i].translation);
      const float d = glm::length(goal - pt.position[start]);
      if (d < la + lb - 1e-3f && d > std::fabs(la - lb) + 1e-3f) {
        EXPECT_LT(glm::length(pt.position[i] - goal), 1e-4f) << dst.names[i] << " at " << t;
        ++reached;
      }
      const quat ds = ps.rotation[i] * glm::conjugate(rest_s.rotation[i]), dt = pt.rotation[i] * glm::conjugate(rest_t.rotation[i]);
      EXPECT_LT(degreesBetween(ds, dt), 1e-2f) << dst.names[i] << ": keeps its transferred rotation";
      const auto parent = std::size_t(dst.parents[i]);
      EXPECT_NEAR(glm::length(pt.position[i] - pt.position[parent]), glm::length(dst.rest[i].translation), 1e-5f);
    }
  }
  EXPECT_GE(reached, 12) << "of 20 goals: most are within reach";
}

TEST(Retarget, TheSourceAtItsRestPutsTheTargetAtItsRest) {
  // A T-pose clip on an A-pose character: the rest difference cancels, no limb bends.
  const SkeletonData src = test::humanoidRig(RigNames::vrm);
  const SkeletonData dst = test::reposedRig(RigNames::mixamo, 0.8f, 40.0f);
  ClipData still;
  still.name = "still";
  for (std::size_t j = 0; j < src.size(); ++j) {
    JointTrack t;
    t.name = src.names[j];
    t.rotation.times = {0};
    t.rotation.values = {src.rest[j].rotation};
    still.tracks.push_back(t);
  }
  const ClipData out = retarget(still, src, dst);
  const AnimationClip b = bound(out, dst);
  const auto local = localAt(b, dst, 0.0f);
  for (std::size_t j = 0; j < dst.size(); ++j) {
    EXPECT_LT(degreesBetween(local[j].rotation, dst.rest[j].rotation), 1e-3f) << dst.names[j];
    EXPECT_NEAR(glm::length(local[j].translation - dst.rest[j].translation), 0.0f, 1e-6f) << dst.names[j];
  }
}

TEST(Retarget, UnmappedJointsKeepTheirRestPose) {
  const SkeletonData src = test::humanoidRig(RigNames::mixamo);
  SkeletonData dst = test::humanoidRig(RigNames::unreal);
  dst.names[test::kLHand] = "hand_l_prop";  // no convention names it, no source joint has its name
  const ClipData out = retarget(test::wholeBodyClip(src), src, dst);
  for (const JointTrack& t : out.tracks) EXPECT_NE(t.name, "hand_l_prop");
  EXPECT_EQ(out.tracks.size(), dst.size() - 1);
}

TEST(Retarget, ReferencePoseIsTheSkinsBindPose) {
  // Rest = a posed frame (arms down); the skin's bind pose is the T-pose.
  const SkeletonData tpose = test::humanoidRig();
  const SkeletonData posed = test::reposedRig(RigNames::mixamo, 1.0f, 60.0f);
  const Pose bind = poseOf(tpose, tpose.rest, {});
  std::vector<mat4> model(tpose.size());
  ASSERT_TRUE((anim::LocalToModelJob{tpose.parents, tpose.rest, tpose.rest_matrix, {}, mat4(1.0f), model}.run()));
  SkinData skin;
  for (std::int32_t j : {test::kHips, test::kSpine, test::kChest, test::kLArm}) {  // the left forearm is no skin joint
    skin.joints.push_back(j);
    skin.inverse_bind.push_back(glm::inverse(model[std::size_t(j)]));
  }
  const SkinData* skins[] = {&skin};
  const std::vector<mat4> ref = anim::referencePose(posed, skins);
  ASSERT_EQ(ref.size(), posed.size());
  for (std::size_t j : {std::size_t(test::kLArm), std::size_t(test::kLForeArm), std::size_t(test::kLHand)}) {
    EXPECT_LT(glm::length(vec3(ref[j][3]) - bind.position[j]), 1e-5f) << posed.names[j] << ": the T-pose";
    EXPECT_LT(degreesBetween(glm::quat_cast(mat3(ref[j])), bind.rotation[j]), 1e-3f) << posed.names[j];
  }
  // The right arm is in no skin: its parent's reference times its (posed) rest.
  const Pose rest = poseOf(posed, posed.rest, {});
  EXPECT_LT(degreesBetween(glm::quat_cast(mat3(ref[test::kRArm])), rest.rotation[test::kRArm]), 1e-3f);
}

TEST(Retarget, BadMapsAreErrors) {
  const SkeletonData s = test::humanoidRig();
  const ClipData clip = test::wholeBodyClip(s);
  JointMap short_map = JointMap::identity(s);
  short_map.source.pop_back();
  auto r = anim::retargetClip(clip, {&s, {}}, {&s, {}}, short_map);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::invalid_argument);
  JointMap none = JointMap::identity(s);
  none.source.assign(s.size(), -1);
  r = anim::retargetClip(clip, {&s, {}}, {&s, {}}, none);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::not_found);
  const std::vector<mat4> two(2, mat4(1.0f));
  r = anim::retargetClip(clip, {&s, two}, {&s, {}}, JointMap::identity(s));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::invalid_argument);
}

}  // namespace
}  // namespace ossa
