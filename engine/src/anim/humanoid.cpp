#include "ossa/anim/humanoid.hpp"

#include <array>
#include <cctype>
#include <string>
#include <vector>

namespace ossa::anim {
namespace {

// The body bones (everything but the fingers) and their names per convention;
// "" where a convention has no such bone.
struct BodyBone {
  std::string_view vrm, mixamo, rigify, unreal;
};
constexpr BodyBone kBody[] = {
    {"hips", "Hips", "DEF-spine", "pelvis"},
    {"spine", "Spine", "DEF-spine.001", "spine_01"},
    {"chest", "Spine1", "DEF-spine.002", "spine_02"},
    {"upperChest", "Spine2", "DEF-spine.003", "spine_03"},
    {"neck", "Neck", "DEF-spine.004", "neck_01"},
    {"head", "Head", "DEF-spine.006", "head"},
    {"leftEye", "LeftEye", "", ""},
    {"rightEye", "RightEye", "", ""},
    {"jaw", "", "", ""},
    {"leftUpperLeg", "LeftUpLeg", "DEF-thigh.L", "thigh_l"},
    {"leftLowerLeg", "LeftLeg", "DEF-shin.L", "calf_l"},
    {"leftFoot", "LeftFoot", "DEF-foot.L", "foot_l"},
    {"leftToes", "LeftToeBase", "DEF-toe.L", "ball_l"},
    {"rightUpperLeg", "RightUpLeg", "DEF-thigh.R", "thigh_r"},
    {"rightLowerLeg", "RightLeg", "DEF-shin.R", "calf_r"},
    {"rightFoot", "RightFoot", "DEF-foot.R", "foot_r"},
    {"rightToes", "RightToeBase", "DEF-toe.R", "ball_r"},
    {"leftShoulder", "LeftShoulder", "DEF-shoulder.L", "clavicle_l"},
    {"leftUpperArm", "LeftArm", "DEF-upper_arm.L", "upperarm_l"},
    {"leftLowerArm", "LeftForeArm", "DEF-forearm.L", "lowerarm_l"},
    {"leftHand", "LeftHand", "DEF-hand.L", "hand_l"},
    {"rightShoulder", "RightShoulder", "DEF-shoulder.R", "clavicle_r"},
    {"rightUpperArm", "RightArm", "DEF-upper_arm.R", "upperarm_r"},
    {"rightLowerArm", "RightForeArm", "DEF-forearm.R", "lowerarm_r"},
    {"rightHand", "RightHand", "DEF-hand.R", "hand_r"},
};

// Fingers: VRM's segment names, then each convention's finger name; the
// segments are numbered 1..3 in the other conventions.
struct Finger {
  std::string_view vrm, mixamo, rigify, unreal;
  std::array<std::string_view, 3> segments;
};
constexpr Finger kFingers[] = {
    {"Thumb", "Thumb", "thumb", "thumb", {"Metacarpal", "Proximal", "Distal"}},
    {"Index", "Index", "f_index", "index", {"Proximal", "Intermediate", "Distal"}},
    {"Middle", "Middle", "f_middle", "middle", {"Proximal", "Intermediate", "Distal"}},
    {"Ring", "Ring", "f_ring", "ring", {"Proximal", "Intermediate", "Distal"}},
    {"Little", "Pinky", "f_pinky", "pinky", {"Proximal", "Intermediate", "Distal"}},
};

constexpr std::size_t kConventions = 4;  // vrm, mixamo, rigify, unreal

// Per canonical bone, its name in each convention (index convention - 1).
struct Table {
  std::vector<std::string_view> bones;
  std::vector<std::array<std::string, kConventions>> names;
  std::vector<std::string> finger_bones;  // storage of the fingers' canonical names
};

void addFingers(Table& t) {
  t.finger_bones.reserve(2 * std::size(kFingers) * 3);
  for (const bool left : {true, false}) {
    const std::string side = left ? "left" : "right";
    for (const Finger& f : kFingers)
      for (std::size_t s = 0; s < 3; ++s) {
        const std::string n = std::to_string(s + 1);
        t.finger_bones.push_back(side + std::string(f.vrm) + std::string(f.segments[s]));
        t.names.push_back({t.finger_bones.back(), (left ? "LeftHand" : "RightHand") + std::string(f.mixamo) + n,
                           "DEF-" + std::string(f.rigify) + ".0" + n + (left ? ".L" : ".R"),
                           std::string(f.unreal) + "_0" + n + (left ? "_l" : "_r")});
      }
  }
  for (const std::string& b : t.finger_bones) t.bones.push_back(b);
}

const Table& table() {
  static const Table t = [] {
    Table out;
    for (const BodyBone& b : kBody) {
      out.bones.push_back(b.vrm);
      out.names.push_back({std::string(b.vrm), std::string(b.mixamo), std::string(b.rigify), std::string(b.unreal)});
    }
    addFingers(out);
    return out;
  }();
  return t;
}

// "mixamorig:Hips", "mixamorig12:Hips", "mixamorig_Hips" -> "Hips"; other names as they are.
std::string_view stripMixamoPrefix(std::string_view joint) {
  constexpr std::string_view kPrefix = "mixamorig";
  if (joint.substr(0, kPrefix.size()) != kPrefix) return joint;
  std::size_t i = kPrefix.size();
  while (i < joint.size() && std::isdigit(static_cast<unsigned char>(joint[i]))) ++i;
  if (i < joint.size() && (joint[i] == ':' || joint[i] == '_')) return joint.substr(i + 1);
  return joint;
}

}  // namespace

const char* conventionName(HumanoidConvention convention) {
  switch (convention) {
    case HumanoidConvention::vrm: return "vrm";
    case HumanoidConvention::mixamo: return "mixamo";
    case HumanoidConvention::rigify: return "rigify";
    case HumanoidConvention::unreal: return "unreal";
    case HumanoidConvention::none: break;
  }
  return "none";
}

std::span<const std::string_view> humanoidBones() { return table().bones; }

std::int32_t humanoidBone(std::string_view name) {
  const auto& bones = table().bones;
  for (std::size_t i = 0; i < bones.size(); ++i)
    if (bones[i] == name) return static_cast<std::int32_t>(i);
  return -1;
}

std::int32_t humanoidBoneOf(HumanoidConvention convention, std::string_view joint) {
  if (convention == HumanoidConvention::none || joint.empty()) return -1;
  const std::size_t c = static_cast<std::size_t>(convention) - 1;
  if (convention == HumanoidConvention::mixamo) joint = stripMixamoPrefix(joint);
  const auto& names = table().names;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (!names[i][c].empty() && names[i][c] == joint) return static_cast<std::int32_t>(i);
  return -1;
}

HumanoidConvention detectConvention(const SkeletonData& skeleton) {
  HumanoidConvention best = HumanoidConvention::none;
  std::size_t best_count = 3;  // fewer than 4 names: no convention
  for (auto c : {HumanoidConvention::vrm, HumanoidConvention::mixamo, HumanoidConvention::rigify,
                 HumanoidConvention::unreal}) {
    std::size_t n = 0;
    for (const std::string& name : skeleton.names) n += humanoidBoneOf(c, name) >= 0 ? 1 : 0;
    if (n > best_count) {
      best = c;
      best_count = n;
    }
  }
  return best;
}

}  // namespace ossa::anim
