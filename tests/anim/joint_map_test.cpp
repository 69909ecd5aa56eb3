// Humanoid conventions and mapJoints (engine/include/ossa/anim/humanoid.hpp, joint_map.hpp).
#include "ossa/anim/joint_map.hpp"

#include <gtest/gtest.h>

#include "anim/humanoid_rig.hpp"

namespace ossa {
namespace {

using anim::HumanoidConvention;
using anim::JointMapEntry;
using anim::JointMapSpec;
using test::RigNames;

TEST(Humanoid, CanonicalBonesAreVrmsFiftyFive) {
  EXPECT_EQ(anim::humanoidBones().size(), 55u);
  EXPECT_EQ(anim::humanoidBones()[0], "hips");
  EXPECT_GE(anim::humanoidBone("leftLittleDistal"), 0);
  EXPECT_GE(anim::humanoidBone("rightThumbMetacarpal"), 0);
  EXPECT_EQ(anim::humanoidBone("LeftHand"), -1);
}

TEST(Humanoid, EachConventionNamesItsBones) {
  using anim::humanoidBone;
  using anim::humanoidBoneOf;
  EXPECT_EQ(humanoidBoneOf(HumanoidConvention::mixamo, "mixamorig:LeftForeArm"), humanoidBone("leftLowerArm"));
  EXPECT_EQ(humanoidBoneOf(HumanoidConvention::mixamo, "mixamorig7:Spine2"), humanoidBone("upperChest"));
  EXPECT_EQ(humanoidBoneOf(HumanoidConvention::mixamo, "mixamorig_LeftHandPinky2"), humanoidBone("leftLittleIntermediate"));
  EXPECT_EQ(humanoidBoneOf(HumanoidConvention::mixamo, "LeftUpLeg"), humanoidBone("leftUpperLeg"));
  EXPECT_EQ(humanoidBoneOf(HumanoidConvention::mixamo, "mixamorig:HeadTop_End"), -1);
  EXPECT_EQ(humanoidBoneOf(HumanoidConvention::rigify, "DEF-spine"), humanoidBone("hips"));
  EXPECT_EQ(humanoidBoneOf(HumanoidConvention::rigify, "DEF-f_index.02.R"), humanoidBone("rightIndexIntermediate"));
  EXPECT_EQ(humanoidBoneOf(HumanoidConvention::rigify, "DEF-thumb.01.L"), humanoidBone("leftThumbMetacarpal"));
  EXPECT_EQ(humanoidBoneOf(HumanoidConvention::unreal, "calf_r"), humanoidBone("rightLowerLeg"));
  EXPECT_EQ(humanoidBoneOf(HumanoidConvention::unreal, "pinky_03_l"), humanoidBone("leftLittleDistal"));
  EXPECT_EQ(humanoidBoneOf(HumanoidConvention::unreal, "root"), -1);
  EXPECT_EQ(humanoidBoneOf(HumanoidConvention::vrm, "leftToes"), humanoidBone("leftToes"));
  EXPECT_EQ(humanoidBoneOf(HumanoidConvention::none, "hips"), -1);
}

TEST(Humanoid, DetectsTheConventionByTheNamesItFinds) {
  EXPECT_EQ(anim::detectConvention(test::humanoidRig(RigNames::mixamo)), HumanoidConvention::mixamo);
  EXPECT_EQ(anim::detectConvention(test::humanoidRig(RigNames::unreal)), HumanoidConvention::unreal);
  EXPECT_EQ(anim::detectConvention(test::humanoidRig(RigNames::vrm)), HumanoidConvention::vrm);
  EXPECT_EQ(anim::detectConvention(test::humanoidRig(RigNames::custom)), HumanoidConvention::none);
}

TEST(JointMap, MapsAcrossConventionsThroughTheCanonicalBones) {
  const SkeletonData mixamo = test::humanoidRig(RigNames::mixamo), unreal = test::humanoidRig(RigNames::unreal);
  auto map = anim::mapJoints(mixamo, unreal);
  ASSERT_TRUE(map) << map.error().str();
  EXPECT_EQ(map->target_names, "unreal");
  EXPECT_EQ(map->source_names, "mixamo");
  for (std::size_t j = 0; j < unreal.size(); ++j) EXPECT_EQ(map->source[j], std::int32_t(j)) << unreal.names[j];
  EXPECT_EQ(map->root, test::kHips);
  EXPECT_EQ(map->bone[test::kLForeArm], anim::humanoidBone("leftLowerArm"));
}

TEST(JointMap, FallsBackToSameNamesAndKeepsTheRestUnmapped) {
  const SkeletonData a = test::humanoidRig(RigNames::custom);
  SkeletonData b = a;
  b.names[test::kHead] = "hat";
  auto map = anim::mapJoints(a, b);
  ASSERT_TRUE(map) << map.error().str();
  EXPECT_EQ(map->target_names, "none");
  EXPECT_EQ(map->source[test::kHead], -1);
  EXPECT_EQ(map->source[test::kNeck], test::kNeck);
  EXPECT_EQ(map->mappedCount(), a.size() - 1);
  EXPECT_EQ(map->root, 0) << "no hips bone: the topmost mapped node";
}

/// The custom rig described in canonical bones, as a map file would.
std::vector<JointMapEntry> customDescription() {
  const auto vrm = test::rigNames(RigNames::vrm), custom = test::rigNames(RigNames::custom);
  std::vector<JointMapEntry> d;
  for (std::size_t j = 0; j < vrm.size(); ++j) d.push_back({vrm[j], custom[j], "/humanoid/" + vrm[j]});
  return d;
}

TEST(JointMap, AHumanoidDescriptionNamesEitherSide) {
  const SkeletonData custom = test::humanoidRig(RigNames::custom), mixamo = test::humanoidRig(RigNames::mixamo);
  JointMapSpec spec;
  spec.humanoids.push_back(customDescription());
  for (bool custom_is_target : {true, false}) {
    const SkeletonData& to = custom_is_target ? custom : mixamo;
    const SkeletonData& from = custom_is_target ? mixamo : custom;
    auto map = anim::mapJoints(from, to, spec);
    ASSERT_TRUE(map) << map.error().str();
    EXPECT_EQ(map->mappedCount(), to.size());
    EXPECT_EQ(custom_is_target ? map->target_names : map->source_names, "file");
    for (std::size_t j = 0; j < to.size(); ++j) EXPECT_EQ(map->source[j], std::int32_t(j)) << to.names[j];
  }
}

TEST(JointMap, PairsOverrideAndUnmap) {
  const SkeletonData a = test::humanoidRig(RigNames::vrm), b = test::humanoidRig(RigNames::unreal);
  JointMapSpec spec;
  spec.pairs = {{"hand_l", "rightHand", "/map/hand_l"}, {"head", "", "/map/head"}};
  auto map = anim::mapJoints(a, b, spec);
  ASSERT_TRUE(map) << map.error().str();
  EXPECT_EQ(map->source[test::kLHand], test::kRHand);
  EXPECT_EQ(map->source[test::kHead], -1);
}

TEST(JointMap, ErrorsNameTheFileAndTheEntry) {
  const SkeletonData a = test::humanoidRig(RigNames::vrm), b = test::humanoidRig(RigNames::custom);
  JointMapSpec spec;
  spec.file = "rig.json";
  spec.humanoids.push_back(customDescription());
  spec.humanoids[0][3] = {"nek", "neck", "/humanoid/nek"};
  auto map = anim::mapJoints(a, b, spec);
  ASSERT_FALSE(map);
  EXPECT_EQ(map.error().code, Errc::invalid_argument);
  EXPECT_EQ(map.error().file, "rig.json");
  EXPECT_EQ(map.error().element, "/humanoid/nek");

  spec.humanoids[0] = customDescription();
  spec.humanoids[0][4].value = "skul";
  map = anim::mapJoints(a, b, spec);
  ASSERT_FALSE(map);
  EXPECT_EQ(map.error().code, Errc::not_found);
  EXPECT_EQ(map.error().element, "/humanoid/head");
  EXPECT_NE(map.error().message.find("'skul'"), std::string::npos) << map.error().message;

  spec.humanoids.clear();
  spec.pairs = {{"ribs", "chestt", "/map/ribs"}};
  map = anim::mapJoints(a, b, spec);
  ASSERT_FALSE(map);
  EXPECT_EQ(map.error().str(), "rig.json: /map/ribs: the source skeleton has no joint 'chestt'");
}

}  // namespace
}  // namespace ossa
