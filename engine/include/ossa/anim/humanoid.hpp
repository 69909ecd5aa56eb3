#pragma once
// Humanoid bone names: one canonical list and the naming conventions of the
// common rigs, so that a clip of one rig can be retargeted onto another
// (retarget.hpp, joint_map.hpp).
//
// The canonical bones are VRM 1.0's humanoid bone names (hips, spine, chest,
// upperChest, neck, head, leftShoulder, leftUpperArm, leftLowerArm, leftHand,
// leftUpperLeg, leftLowerLeg, leftFoot, leftToes, the eyes and jaw, and three
// segments per finger: leftThumbMetacarpal/Proximal/Distal,
// leftIndexProximal/Intermediate/Distal, ... leftLittleDistal), 55 in all.
// "left" is the character's own left.
//
// Each convention names a subset of them:
//   vrm     the canonical names themselves
//   mixamo  mixamorig:Hips, Spine, Spine1 (chest), Spine2 (upperChest), LeftArm
//           (upper arm), LeftForeArm, LeftUpLeg, LeftLeg, LeftToeBase,
//           LeftHandThumb1..3, LeftHandPinky1..3 (little); the prefix may be
//           "mixamorig:", "mixamorig<digits>:", "mixamorig_" or absent
//   rigify  Blender Rigify's deform bones: DEF-spine (hips), DEF-spine.001..003,
//           DEF-spine.004 (neck), DEF-spine.006 (head), DEF-upper_arm.L,
//           DEF-forearm.L, DEF-thigh.L, DEF-shin.L, DEF-toe.L, DEF-f_index.01.L ...
//   unreal  the UE4 mannequin: pelvis, spine_01..03, neck_01, head, clavicle_l,
//           upperarm_l, lowerarm_l, hand_l, thigh_l, calf_l, foot_l, ball_l,
//           thumb_01_l, index_01_l ... pinky_03_l
// Joints a convention does not name (twist and end bones, root, props) have no
// canonical bone.
#include <cstdint>
#include <span>
#include <string_view>

#include "ossa/assets/model_asset.hpp"

namespace ossa::anim {

/// A naming convention of humanoid rigs; `none`: no convention names the skeleton.
enum class HumanoidConvention : std::uint8_t { none, vrm, mixamo, rigify, unreal };

/// Lower-case name of a convention ("mixamo"), for inspect and messages.
const char* conventionName(HumanoidConvention convention);

/// The canonical bone names, in the order of VRM 1.0's specification (hips first).
std::span<const std::string_view> humanoidBones();

/// Index of the canonical bone `name` in humanoidBones(), or -1 (case-sensitive).
std::int32_t humanoidBone(std::string_view name);

/// Index of the canonical bone a joint named `joint` is under `convention`, or -1.
std::int32_t humanoidBoneOf(HumanoidConvention convention, std::string_view joint);

/// The convention that names the most nodes of `skeleton` (ties: the earlier in
/// the enum); `none` when the best names fewer than 4.
HumanoidConvention detectConvention(const SkeletonData& skeleton);

}  // namespace ossa::anim
