// Foot IK (anim/ik.hpp, FootIk) on the sample's walk: on a 15 degree slope, at the walk's
// contact frames, both soles (the lowest skinned vertex of each foot) are within 1 cm of the
// plane with foot IK, and one of them is not without it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "ossa/anim/ik.hpp"
#include "ossa/anim/systems.hpp"
#include "ossa/render/skin_palette.hpp"
#include "support/model_fixture.hpp"

namespace ossa {
namespace {

struct Walk {
  std::shared_ptr<const ModelResources> model;
  World world;
  Entity root{};
  std::int32_t feet[2] = {-1, -1};
};

void load(Walk& w, bool foot_ik, vec3 normal) {
  auto asset = test::importFile(test::sampleCharacter());
  ASSERT_TRUE(asset) << asset.error().str();
  auto model = createModelResourcesCpu(std::move(*asset));
  ASSERT_TRUE(model) << model.error().str();
  w.model = *model;
  w.root = spawnCharacter(w.world, w.model, Trs{}, w.model->findClip("walk"));
  auto feet = findFeet(*w.model->skeleton);
  ASSERT_TRUE(feet) << feet.error().str();
  w.feet[0] = feet->left;
  w.feet[1] = feet->right;
  feet->plane_normal = normal;
  if (foot_ik) w.world.add<FootIk>(w.root, *feet);
  w.world.get<AnimationPlayer>(w.root).playing = false;
}

/// Per foot, the lowest signed distance to the plane (through the origin, normal n) of the
/// skinned vertices that the foot's joint weighs most.
std::array<float, 2> soles(Walk& w, float time, vec3 n) {
  w.world.get<AnimationPlayer>(w.root).time = time;
  updateScene(w.world, 0.0f);
  std::array<float, 2> lowest{1e9f, 1e9f};
  for (auto [e, mesh] : w.world.view<const SkinnedMesh>()) {
    (void)e;
    const MeshData& m = *mesh.data;
    std::vector<vec3> pos(m.positions.size()), nrm(m.normals.size());
    anim::SkinningSpans spans = anim::SkinningSpans::forMesh(m);
    spans.out_positions = pos;
    spans.out_normals = nrm;
    EXPECT_TRUE(skinOnCpu(mesh, spans));
    for (std::size_t v = 0; v < pos.size(); ++v) {
      int top = 0;
      for (int i = 1; i < 4; ++i)
        if (m.weights[v][i] > m.weights[v][top]) top = i;
      const std::int32_t joint = m.skin.joints[m.joints[v][top]];
      for (int k = 0; k < 2; ++k)
        if (joint == w.feet[k]) lowest[k] = std::min(lowest[k], glm::dot(pos[v], n));
    }
  }
  return lowest;
}

TEST(FootIk, OnASlopeBothSolesTouchTheGroundAtTheWalksContactFrames) {
  const vec3 flat(0, 1, 0), slope = tiltedGroundNormal(15.0f);
  Walk reference, plain, grounded;
  load(reference, false, flat);
  load(plain, false, slope);
  load(grounded, true, slope);
  const AnimationClip& clip = *reference.model->findClip("walk");
  int contacts = 0;
  float worst_plain = 0.0f, worst_ik = 0.0f;
  for (float t = clip.start(); t < clip.end(); t += 1.0f / 30.0f) {
    const auto on_flat = soles(reference, t, flat);
    const auto without = soles(plain, t, slope), with = soles(grounded, t, slope);
    for (int k = 0; k < 2; ++k) {
      if (std::abs(on_flat[k]) > 0.01f) continue;  // the foot is in the air on flat ground
      ++contacts;
      worst_plain = std::max(worst_plain, std::abs(without[k]));
      worst_ik = std::max(worst_ik, std::abs(with[k]));
      EXPECT_LT(std::abs(with[k]), 0.01f) << "foot " << k << " at t = " << t;
    }
  }
  EXPECT_GT(contacts, 4);
  EXPECT_GT(worst_plain, 0.01f);  // without foot IK a sole is off the slope
  RecordProperty("worst_sole_gap_mm_with_ik", static_cast<int>(worst_ik * 1000.0f));
}

TEST(FootIk, FindsTheFeetOfTheUsualNamingsAndRejectsOthers) {
  const auto skel = [](std::vector<std::string> names) {
    SkeletonData s;
    s.names = std::move(names);
    s.parents = {-1, 0, 1, 2, 1, 4, 5};
    s.rest.assign(s.names.size(), Trs{});
    s.rest_matrix.assign(s.names.size(), mat4(1.0f));
    s.is_joint.assign(s.names.size(), true);
    return s;
  };
  for (const auto& names : std::vector<std::vector<std::string>>{
           {"Hips", "Spine", "mixamorig:LeftUpLeg", "mixamorig:LeftFoot", "x", "y", "mixamorig:RightFoot"},
           {"root", "pelvis", "thigh_l", "foot_l", "thigh_r", "calf_r", "foot_r"},
           {"root", "DEF-spine", "DEF-shin.L", "DEF-foot.L", "DEF-thigh.R", "DEF-shin.R", "DEF-foot.R"},
           {"hips", "a", "leftLowerLeg", "leftFoot", "b", "rightLowerLeg", "rightFoot"}}) {
    auto f = findFeet(skel(names));
    ASSERT_TRUE(f) << names[3] << ": " << f.error().str();
    EXPECT_EQ(f->left, 3) << names[3];
    EXPECT_EQ(f->right, 6) << names[6];
  }
  EXPECT_FALSE(findFeet(skel({"a", "b", "c", "d", "e", "f", "g"})));
  auto named = findFeet(skel({"a", "b", "c", "d", "e", "f", "g"}), "d", "g");
  ASSERT_TRUE(named);
  EXPECT_EQ(named->left, 3);
  EXPECT_FALSE(findFeet(skel({"a", "b", "c", "d", "e", "f", "g"}), "b", "g"));  // b has no grandparent
  EXPECT_FALSE(findFeet(skel({"a", "b", "c", "d", "e", "f", "g"}), "nope", "g"));
}

}  // namespace
}  // namespace ossa
