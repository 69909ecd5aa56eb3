#pragma once
// A small humanoid skeleton (17 joints, T-pose, hips 1 m up) under any naming
// convention, re-posed and scaled copies of it, and a clip that moves every joint:
// the skeletons the retargeting tests play clips across.
#include <cmath>
#include <string>
#include <vector>

#include "anim/fixtures.hpp"

namespace ossa::test {

/// Joint names of the rig in the order of humanoidRig(): Mixamo, Unreal, VRM and custom (the sample's style).
enum class RigNames { mixamo, unreal, vrm, custom };

inline std::vector<std::string> rigNames(RigNames n) {
  switch (n) {
    case RigNames::mixamo:
      return {"mixamorig:Hips", "mixamorig:Spine", "mixamorig:Spine1", "mixamorig:Neck", "mixamorig:Head",
              "mixamorig:LeftArm", "mixamorig:LeftForeArm", "mixamorig:LeftHand", "mixamorig:RightArm",
              "mixamorig:RightForeArm", "mixamorig:RightHand", "mixamorig:LeftUpLeg", "mixamorig:LeftLeg",
              "mixamorig:LeftFoot", "mixamorig:RightUpLeg", "mixamorig:RightLeg", "mixamorig:RightFoot"};
    case RigNames::unreal:
      return {"pelvis", "spine_01", "spine_02", "neck_01", "head", "upperarm_l", "lowerarm_l", "hand_l", "upperarm_r",
              "lowerarm_r", "hand_r", "thigh_l", "calf_l", "foot_l", "thigh_r", "calf_r", "foot_r"};
    case RigNames::vrm:
      return {"hips", "spine", "chest", "neck", "head", "leftUpperArm", "leftLowerArm", "leftHand", "rightUpperArm",
              "rightLowerArm", "rightHand", "leftUpperLeg", "leftLowerLeg", "leftFoot", "rightUpperLeg",
              "rightLowerLeg", "rightFoot"};
    case RigNames::custom:
      break;
  }
  return {"pelvis_bone", "belly", "ribs", "neck", "skull", "arm_L", "elbow_L", "wrist_L", "arm_R", "elbow_R",
          "wrist_R", "leg_L", "knee_L", "ankle_L", "leg_R", "knee_R", "ankle_R"};
}

/// Node indices of the rig.
enum RigJoint { kHips, kSpine, kChest, kNeck, kHead, kLArm, kLForeArm, kLHand, kRArm, kRForeArm, kRHand,
                kLUpLeg, kLLeg, kLFoot, kRUpLeg, kRLeg, kRFoot, kRigJoints };

/// The rig: T-pose, +Z forward, the character's left at +X, hips at (0, 1, 0);
/// the spine and legs carry small rest rotations so that no rest local is the identity by accident.
inline SkeletonData humanoidRig(RigNames names = RigNames::mixamo) {
  const std::vector<std::int32_t> parents = {-1, 0, 1, 2, 3, 2, 5, 6, 2, 8, 9, 0, 11, 12, 0, 14, 15};
  const quat lean = axisAngle(6, {1, 0, 0}), back = axisAngle(-6, {1, 0, 0}), splay = axisAngle(3, {0, 0, 1});
  std::vector<Trs> rest = {
      trs({0, 1, 0}),          trs({0, 0.1f, 0}, lean), trs({0, 0.15f, 0}, back), trs({0, 0.2f, 0}),
      trs({0, 0.1f, 0}),       trs({0.2f, 0.15f, 0}),   trs({0.3f, 0, 0}),        trs({0.25f, 0, 0}),
      trs({-0.2f, 0.15f, 0}),  trs({-0.3f, 0, 0}),      trs({-0.25f, 0, 0}),      trs({0.1f, -0.05f, 0}, splay),
      trs({0, -0.45f, 0}),     trs({0, -0.45f, 0}),     trs({-0.1f, -0.05f, 0}, glm::conjugate(splay)),
      trs({0, -0.45f, 0}),     trs({0, -0.45f, 0})};
  return makeSkeletonData(rigNames(names), parents, rest);
}

/// The rig with every bone `scale` times as long and the upper arms rotated `arms_down` degrees down (an A-pose).
inline SkeletonData reposedRig(RigNames names, float scale, float arms_down) {
  SkeletonData s = humanoidRig(names);
  for (Trs& t : s.rest) t.translation *= scale;
  s.rest[kLArm].rotation = axisAngle(-arms_down, {0, 0, 1}) * s.rest[kLArm].rotation;
  s.rest[kRArm].rotation = axisAngle(arms_down, {0, 0, 1}) * s.rest[kRArm].rotation;
  s.rest_matrix.clear();
  for (const Trs& t : s.rest) s.rest_matrix.push_back(toMatrix(t));
  return s;
}

/// A clip on `s`: every joint rotates (keys at 0, 0.25 .. 1 s about joint-specific axes, from its rest
/// rotation), the hips also bob and sway; named by the skeleton's joint names.
inline ClipData wholeBodyClip(const SkeletonData& s) {
  ClipData c;
  c.name = "dance";
  c.start = 0;
  c.end = 1;
  const std::vector<float> times = {0, 0.25f, 0.5f, 0.75f, 1};
  for (std::size_t j = 0; j < s.size(); ++j) {
    JointTrack t;
    t.name = s.names[j];
    const vec3 axis(std::sin(float(j) + 1.0f), std::cos(2.0f * float(j)), 0.5f);
    for (std::size_t k = 0; k < times.size(); ++k) {
      t.rotation.times.push_back(times[k]);
      t.rotation.values.push_back(s.rest[j].rotation * axisAngle(35.0f * std::sin(3.0f * times[k] + float(j)), axis));
    }
    if (j == kHips) {
      t.translation.times = times;
      for (float tk : times) t.translation.values.push_back(vec3(0.1f * std::sin(6 * tk), 1 - 0.08f * tk, 0.3f * tk));
    }
    c.tracks.push_back(std::move(t));
  }
  return c;
}

}  // namespace ossa::test
