// Root motion: the joint, the step's motion across wraps, speeds, crossfades and layers,
// the in-place pose, and the skin's world positions.
#include "ossa/anim/root_motion.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "anim/fixtures.hpp"
#include "ossa/anim/local_to_model_job.hpp"
#include "ossa/anim/sampling_job.hpp"
#include "ossa/anim/skinning_job.hpp"
#include "ossa/anim/systems.hpp"

namespace ossa {
namespace {

constexpr float kDt = 1.0f / 60.0f;

// root (not animated) - hips at (0, 0.9, 0) - leg 0.5 below.
SkeletonData walker() {
  return test::makeSkeletonData({"root", "hips", "leg"}, {-1, 0, 1},
                                {test::trs({0, 0, 0}), test::trs({0, 0.9f, 0}), test::trs({0, -0.5f, 0})});
}

// Hips travel `per_loop` over a 1 s loop (bobbing in y), turning `yaw` degrees; the leg swings.
ClipData walkClip(vec3 per_loop, float yaw = 0.0f, std::string name = "walk") {
  ClipData c;
  c.name = std::move(name);
  c.end = 1.0f;
  JointTrack hips = test::rotationTrack("hips", test::rotations({0, 0.5f, 1}, {0, yaw / 2, yaw}, {0, 1, 0}));
  hips.translation.times = {0, 0.5f, 1};
  hips.translation.values = {{0, 0.9f, 0}, vec3(0, 0.95f, 0) + per_loop * 0.5f, vec3(0, 0.9f, 0) + per_loop};
  c.tracks.push_back(hips);
  c.tracks.push_back(test::rotationTrack("leg", test::rotations({0, 0.5f, 1}, {-30, 30, -30}, {1, 0, 0})));
  return c;
}

MeshData walkerMesh() {
  MeshData m;
  m.name = "walker";
  m.positions = {{0.1f, 0.9f, 0.1f}, {0, 0.4f, 0.05f}};
  m.normals = {{1, 0, 0}, {1, 0, 0}};
  m.uvs = {{0, 0}, {0, 0}};
  m.joints = {{1, 0, 0, 0}, {2, 0, 0, 0}};
  m.weights = {{1, 0, 0, 0}, {1, 0, 0, 0}};
  m.skin.joints = {0, 1, 2};
  m.skin.inverse_bind = {mat4(1), glm::translate(mat4(1), vec3(0, -0.9f, 0)), glm::translate(mat4(1), vec3(0, -0.4f, 0))};
  m.max_influences = 1;
  return m;
}

struct Walk {
  World world;
  std::shared_ptr<const SkeletonData> skeleton = std::make_shared<const SkeletonData>(walker());
  std::shared_ptr<const MeshData> mesh = std::make_shared<const MeshData>(walkerMesh());

  std::shared_ptr<const AnimationClip> clip(const ClipData& c) const {
    return std::make_shared<const AnimationClip>(AnimationClip::bind(c, *skeleton).value());
  }
  Entity spawn(std::shared_ptr<const AnimationClip> c, bool root_motion, float speed = 1.0f) {
    Entity e = world.create();
    world.add<Transform>(e);
    world.add<Skeleton>(e, makeSkeleton(skeleton));
    AnimationPlayer& p = world.add<AnimationPlayer>(e);
    p.speed = speed;
    play(p, std::move(c), 0.0f);
    if (root_motion) world.add<RootMotion>(e);
    SkinnedMesh& m = world.add<SkinnedMesh>(e);
    m.data = mesh;
    m.skeleton = e;
    return e;
  }
  void frame(float dt = kDt) {
    advancePlayers(world, dt);
    animateSkeletons(world);
    updateTransforms(world);
    updatePalettes(world);
  }
  void run(float seconds) {
    for (int f = 0; f < int(std::lround(seconds / kDt)); ++f) frame();
  }
  std::vector<vec3> skin(Entity e) {  // world positions of the skinned vertices
    const SkinnedMesh& m = world.get<SkinnedMesh>(e);
    std::vector<vec3> p(mesh->vertexCount());
    EXPECT_TRUE((anim::SkinningJob{{mesh->positions, {}, mesh->joints, mesh->weights, p, {}}, m.palette}.run()));
    for (vec3& v : p) v = vec3(world.get<Transform>(e).world * vec4(v, 1));
    return p;
  }
  vec3 at(Entity e) { return world.get<Transform>(e).translation; }
};

TEST(RootMotion, TheDefaultJointIsTheTopmostWithTranslationKeys) {
  Walk w;
  auto walk = w.clip(walkClip({0, 0, 1.2f}));
  EXPECT_EQ(anim::defaultRootMotionJoint(*walk, *w.skeleton), 1);
  EXPECT_EQ(anim::rootMotionJoint(*walk, *w.skeleton).value(), 1);
  EXPECT_EQ(anim::rootMotionJoint(*walk, *w.skeleton, "leg").value(), 2);
  const auto bad = anim::rootMotionJoint(*walk, *w.skeleton, "pelvis");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("'pelvis'"), std::string::npos);
  ClipData still = walkClip({0, 0, 0});
  still.tracks[0].translation = {};
  EXPECT_EQ(anim::defaultRootMotionJoint(*w.clip(still), *w.skeleton), -1);
  EXPECT_FALSE(anim::rootMotionJoint(*w.clip(still), *w.skeleton));
  EXPECT_TRUE(anim::clipMoves(*walk, *w.skeleton));
  EXPECT_FALSE(anim::clipMoves(*w.clip(walkClip({0, 0, 0})), *w.skeleton));
  EXPECT_FALSE(anim::clipMoves(*w.clip(walkClip({0, 0, 0}, 90)), *w.skeleton));  // a turn on the spot
  EXPECT_FALSE(anim::clipMoves(*w.clip(walkClip({0.05f, 0, 0})), *w.skeleton));   // less than a tenth of the hip height
}

// The case: +Z 1.2 m per 1 s loop, 1/60 s steps for 2.5 s: z = 3.0; the skin never
// jumps (at a wrap or anywhere) by more than one frame's motion.
TEST(RootMotion, AccumulatesAcrossLoopWrapsAndTheSkinNeverJumps) {
  Walk w;
  Entity e = w.spawn(w.clip(walkClip({0, 0, 1.2f})), true);
  w.frame(0.0f);
  std::vector<vec3> last = w.skin(e);
  float largest = 0.0f;
  for (int f = 0; f < 150; ++f) {
    w.frame();
    const std::vector<vec3> now = w.skin(e);
    for (std::size_t i = 0; i < now.size(); ++i) largest = std::max(largest, glm::distance(now[i], last[i]));
    last = now;
    // In place: the hips stay over the clip's start in model space.
    const vec3 hips = vec3(w.world.get<Skeleton>(e).model[1][3]);
    EXPECT_NEAR(hips.z, 0.0f, 1e-5f) << f;
    EXPECT_NEAR(hips.x, 0.0f, 1e-5f) << f;
  }
  EXPECT_NEAR(w.at(e).z, 3.0f, 1e-4f);
  EXPECT_NEAR(w.at(e).x, 0.0f, 1e-5f);
  EXPECT_EQ(w.at(e).y, 0.0f);  // horizontal only: the bob stays in the pose
  // One frame moves the hips 1.2 / 60 = 0.02 m forward, the leg's swing ~0.01 m: a wrong
  // wrap would move the skin by the loop's 1.2 m.
  EXPECT_LT(largest, 0.02f + 0.012f);
  EXPECT_GT(largest, 0.019f);
}

TEST(RootMotion, AnySpeedIntegratesTheSamePath) {
  for (const float speed : {-1.0f, 2.5f, 0.37f, -3.0f}) {
    Walk w;
    Entity e = w.spawn(w.clip(walkClip({0, 0, 1.2f})), true, speed);
    w.run(2.5f);
    EXPECT_NEAR(w.at(e).z, 1.2f * 2.5f * speed, 2e-4f * std::fabs(speed)) << "speed " << speed;
  }
}

TEST(RootMotion, AClipThatDoesNotLoopStopsAtItsEnd) {
  Walk w;
  Entity e = w.spawn(w.clip(walkClip({0.6f, 0, 1.2f})), true);
  w.world.get<AnimationPlayer>(e).loop = false;
  w.run(2.5f);
  EXPECT_NEAR(w.at(e).z, 1.2f, 1e-5f);
  EXPECT_NEAR(w.at(e).x, 0.6f, 1e-5f);
}

// Yaw: 90 degrees per loop for 2.5 loops turns the entity 225 degrees, and the forward
// travel turns with it (a circle's chord, not a straight line).
TEST(RootMotion, YawIsTakenAndTurnsTheEntity) {
  Walk w;
  Entity e = w.spawn(w.clip(walkClip({0, 0, 0}, 90)), true);
  w.run(2.5f);
  EXPECT_LT(test::angleBetween(w.world.get<Transform>(e).rotation, test::axisAngle(225, {0, 1, 0})), 0.01f);
  const quat hips = glm::quat_cast(mat3(w.world.get<Skeleton>(e).model[1]));
  EXPECT_LT(test::angleBetween(hips, quat(1, 0, 0, 0)), 0.01f);  // in place: the pose does not turn
}

TEST(RootMotion, FullTranslationMovesTheEntityUpToo) {
  Walk w;
  Entity e = w.spawn(w.clip(walkClip({0, 0.3f, 1.2f})), true);
  w.world.get<RootMotion>(e).full_translation = true;
  w.run(2.5f);
  EXPECT_NEAR(w.at(e).z, 3.0f, 1e-4f);
  EXPECT_NEAR(w.at(e).y, 0.3f * 2.5f + 0.05f, 1e-4f);  // 2.5 loops of 0.3, and at t = 0.5 the bob's 0.05
}

TEST(RootMotion, TheTransformsRotationAndScaleApplyToTheDelta) {
  Walk w;
  Entity e = w.spawn(w.clip(walkClip({0, 0, 1.2f})), true);
  Transform& t = w.world.get<Transform>(e);
  t.rotation = test::axisAngle(90, {0, 1, 0});  // +Z -> +X
  t.scale = vec3(2.0f);
  w.run(1.0f);
  EXPECT_NEAR(w.at(e).x, 2.4f, 1e-4f);
  EXPECT_NEAR(w.at(e).z, 0.0f, 1e-4f);
}

TEST(RootMotion, CrossfadesAndLayersBlendTheDeltas) {
  Walk w;
  auto walk = w.clip(walkClip({0, 0, 1.2f}));
  auto again = w.clip(walkClip({0, 0, 1.2f}, 0, "again"));
  auto idle = w.clip(walkClip({0, 0, 0}, 0, "idle"));
  Entity fade = w.spawn(walk, true);
  Entity layered = w.spawn(walk, true);
  AnimationLayers& layers = w.world.add<AnimationLayers>(layered);
  addLayer(layers, idle, 1.0f);  // two override layers at 1: half the walk's motion
  w.run(0.3f);
  play(w.world.get<AnimationPlayer>(fade), again, 1.0f);  // the same motion fading into itself
  w.run(2.2f);
  EXPECT_NEAR(w.at(fade).z, 3.0f, 2e-4f);
  EXPECT_NEAR(w.at(layered).z, 1.5f, 1e-4f);
  layers.layers[0].weight = 0.0f;  // the base alone again
  w.run(1.0f);
  EXPECT_NEAR(w.at(layered).z, 2.7f, 2e-4f);
}

// Root motion off (or no RootMotion): today's pose, bit for bit, and the entity stays.
TEST(RootMotion, OffIsTodaysOutputBitForBit) {
  Walk w;
  auto walk = w.clip(walkClip({0.3f, 0, 1.2f}, 20));
  Entity off = w.spawn(walk, true);
  w.world.get<RootMotion>(off).enabled = false;
  Entity none = w.spawn(walk, false);
  for (int f = 0; f < 100; ++f) {
    w.frame();
    const float t = w.world.get<AnimationPlayer>(off).time;
    std::vector<Trs> local(3);
    std::vector<mat4> model(3);
    ASSERT_TRUE((anim::SamplingJob{walk.get(), t, w.skeleton->rest, local}.run()));
    anim::LocalToModelJob ltm;
    ltm.parents = w.skeleton->parents;
    ltm.local = local;
    ltm.rest_matrix = w.skeleton->rest_matrix;
    ltm.animated = walk->animated();
    ltm.output = model;
    ASSERT_TRUE(ltm.run());
    for (Entity e : {off, none}) {
      const Skeleton& k = w.world.get<Skeleton>(e);
      ASSERT_EQ(std::memcmp(k.local.data(), local.data(), sizeof(Trs) * 3), 0) << f;
      ASSERT_EQ(std::memcmp(k.model.data(), model.data(), sizeof(mat4) * 3), 0) << f;
      ASSERT_EQ(w.at(e), vec3(0.0f));
    }
  }
}

// A named joint: the leg (rotation keys only) rides on the hips and travels with them; the
// root, which nothing animates above or at it, does not travel.
TEST(RootMotion, ANamedJointIsUsedForEveryClip) {
  Walk w;
  auto walk = w.clip(walkClip({0, 0, 1.2f}));
  Entity leg = w.spawn(walk, true);
  w.world.get<RootMotion>(leg).joint = "leg";
  Entity root = w.spawn(walk, true);
  w.world.get<RootMotion>(root).joint = "root";
  w.run(2.5f);
  EXPECT_NEAR(w.at(leg).z, 3.0f, 1e-4f);
  EXPECT_NEAR(vec3(w.world.get<Skeleton>(leg).model[2][3]).z, 0.0f, 1e-5f);  // the leg in place
  EXPECT_NEAR(w.at(root).z, 0.0f, 1e-6f);
}

// A graph sets time and advanced itself with playing = false; a paused player stays put.
TEST(RootMotion, HonoursAdvancedSetDirectlyAndConsumesIt) {
  Walk w;
  Entity e = w.spawn(w.clip(walkClip({0, 0, 1.2f})), true);
  AnimationPlayer& p = w.world.get<AnimationPlayer>(e);
  p.playing = false;
  for (int f = 1; f <= 90; ++f) {  // 1.5 s driven by hand, wrapping at 1 s
    p.time = std::fmod(float(f) * kDt, 1.0f);
    p.advanced = kDt;
    w.frame();
    EXPECT_EQ(p.advanced, 0.0f);
  }
  EXPECT_NEAR(w.at(e).z, 1.8f, 1e-4f);
  w.run(1.0f);  // paused, nothing set: no motion
  EXPECT_NEAR(w.at(e).z, 1.8f, 1e-4f);
}

}  // namespace
}  // namespace ossa
