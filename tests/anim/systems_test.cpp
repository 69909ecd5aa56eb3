// The animation systems end to end on a World.
#include "ossa/anim/systems.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <cstdlib>
#include <new>

#include "anim/alloc_count.hpp"
#include "anim/bar.hpp"
#include "ossa/anim/sampling_job.hpp"
#include "ossa/anim/skinning_job.hpp"

// Counts heap allocations while g_counting is set (to prove frames are allocation-free).
namespace ossa::test {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace ossa::test
#if !defined(__SANITIZE_ADDRESS__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  if (ossa::test::g_counting) ++ossa::test::g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
#endif

namespace ossa {
namespace {

using test::g_allocations;
using test::g_counting;

struct Scene {
  World world;
  std::shared_ptr<const SkeletonData> skeleton = std::make_shared<const SkeletonData>(test::barSkeleton());
  std::shared_ptr<const MeshData> mesh = std::make_shared<const MeshData>(test::barMesh());
  std::shared_ptr<const AnimationClip> bend = clip(test::bendClip());

  std::shared_ptr<const AnimationClip> clip(const ClipData& c) const {
    return std::make_shared<const AnimationClip>(AnimationClip::bind(c, *skeleton).value());
  }
  Entity spawn(std::shared_ptr<const AnimationClip> c) {
    Entity e = world.create();
    world.add<Transform>(e);
    world.add<Skeleton>(e, makeSkeleton(skeleton));
    AnimationPlayer& p = world.add<AnimationPlayer>(e);
    play(p, std::move(c), 0.0f);
    SkinnedMesh& m = world.add<SkinnedMesh>(e);
    m.data = mesh;
    m.skeleton = e;
    return e;
  }
  void frame(float dt) {
    updateTransforms(world);
    advancePlayers(world, dt);
    animateSkeletons(world);
    updatePalettes(world);
  }
  vec3 tip(Entity e) {  // skinned position of vertex 5 (0.25, 2, 0)
    const SkinnedMesh& m = world.get<SkinnedMesh>(e);
    std::vector<vec3> p(mesh->vertexCount());
    EXPECT_TRUE((anim::SkinningJob{{mesh->positions, {}, mesh->joints, mesh->weights, p, {}}, m.palette}.run()));
    return p[5];
  }
};

vec3 tipAt(float degrees) {  // (0.25, 1) rotated about (0, 1)
  const float r = glm::radians(degrees);
  return {0.25f * std::cos(r) - std::sin(r), 1 + 0.25f * std::sin(r) + std::cos(r), 0};
}

TEST(Systems, EndToEndPlaybackLoops) {
  Scene s;
  Entity e = s.spawn(s.bend);
  s.frame(0.5f);
  EXPECT_FLOAT_EQ(s.world.get<AnimationPlayer>(e).time, 0.5f);
  EXPECT_LT(glm::distance(s.tip(e), tipAt(45)), 1e-5f);
  s.frame(0.75f);  // 1.25 wraps to 0.25
  EXPECT_NEAR(s.world.get<AnimationPlayer>(e).time, 0.25f, 1e-6f);
  EXPECT_LT(glm::distance(s.tip(e), tipAt(22.5f)), 1e-5f);
  s.world.get<AnimationPlayer>(e).playing = false;
  s.frame(0.3f);
  EXPECT_NEAR(s.world.get<AnimationPlayer>(e).time, 0.25f, 1e-6f);
}

TEST(Systems, NullClipIsTheRestPose) {
  Scene s;
  Entity e = s.spawn(nullptr);
  s.frame(0.1f);
  const Skeleton& k = s.world.get<Skeleton>(e);
  EXPECT_EQ(k.model[0], s.skeleton->rest_matrix[0]);
  EXPECT_EQ(k.model[1], s.skeleton->rest_matrix[0] * s.skeleton->rest_matrix[1]);
  EXPECT_EQ(s.tip(e), vec3(0.25f, 2, 0));
}

TEST(Systems, CrossfadeEndpointsAreThePureClips) {
  Scene s;
  auto a = s.clip(test::bendClip(30, 30, "a"));
  auto b = s.clip(test::bendClip(90, 90, "b"));
  Entity e = s.spawn(a);
  s.frame(0.0f);
  const Trs pure_a = s.world.get<Skeleton>(e).local[1];
  play(s.world.get<AnimationPlayer>(e), b, 1.0f);
  s.frame(0.0f);  // weight 0: exactly clip a
  EXPECT_EQ(s.world.get<Skeleton>(e).local[1].rotation, pure_a.rotation);
  s.frame(0.5f);  // halfway: 60 degrees
  EXPECT_NEAR(test::angleBetween(s.world.get<Skeleton>(e).local[1].rotation, test::axisAngle(60, {0, 0, 1})), 0, 1e-3f);
  EXPECT_TRUE(s.world.get<AnimationPlayer>(e).previous);
  s.frame(0.5f);  // fade done: previous dropped, exactly clip b
  EXPECT_FALSE(s.world.get<AnimationPlayer>(e).previous);
  std::vector<Trs> pure_b(2);
  ASSERT_TRUE((anim::SamplingJob{b.get(), 0.0f, s.skeleton->rest, pure_b}.run()));
  EXPECT_EQ(s.world.get<Skeleton>(e).local[1].rotation, pure_b[1].rotation);
}

TEST(Systems, PlayStartsAtTheEndWhenReversed) {
  Scene s;
  AnimationPlayer p;
  p.speed = -1.0f;
  play(p, s.bend, 0.0f);
  EXPECT_EQ(p.time, 1.0f);
  EXPECT_FALSE(p.previous);
  play(p, s.bend, 0.0f);
  EXPECT_FALSE(p.previous);
}

TEST(Systems, UpdateTransformsFollowsParentsInAnyOrder) {
  World w;
  Entity child = w.create();
  Entity parent = w.create();
  w.add<Transform>(child, vec3(1, 0, 0)).parent = parent;
  Transform& pt = w.add<Transform>(parent, vec3(0, 0, 2));
  pt.rotation = test::axisAngle(90, {0, 1, 0});
  updateTransforms(w);
  const vec3 p = vec3(w.get<Transform>(child).world * vec4(0, 0, 0, 1));
  EXPECT_LT(glm::distance(p, vec3(0, 0, 1)), 1e-6f);  // +X turned to -Z, then +2 Z
  w.destroy(parent);
  updateTransforms(w);  // a dead parent counts as none
  EXPECT_EQ(vec3(w.get<Transform>(child).world[3]), vec3(1, 0, 0));
}

#if !defined(__SANITIZE_ADDRESS__)
TEST(Systems, FramesAfterTheFirstDoNotAllocate) {
  Scene s;
  auto other = s.clip(test::bendClip(-40, 10, "other"));
  std::vector<Entity> es;
  for (int i = 0; i < 8; ++i) es.push_back(s.spawn(s.bend));
  s.frame(0.016f);
  play(s.world.get<AnimationPlayer>(es[0]), other, 0.1f);  // a crossfade in flight
  g_allocations = 0;
  g_counting = true;
  for (int f = 0; f < 20; ++f) s.frame(0.016f);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
}

// The same with key-grid clips (T, R and S keyed on both bones), float and
// 16-bit, crossfading from one to the other.
// A key-grid clip: `bones` turn 0, degrees / 2, degrees about Z over 1 s, translation and
// scale keyed at the same times.
// A clip on one key grid; with `off_grid` its translations keyed at other times (channels).
ClipData gridClip(std::string name, float degrees, std::vector<const char*> bones = {"bone0", "bone1"},
                  bool off_grid = false) {
  ClipData c;
  c.name = std::move(name);
  c.end = 1;
  for (const char* bone : bones) {
    JointTrack j = test::rotationTrack(bone, test::rotations({0, 0.5f, 1}, {0, degrees / 2, degrees}, {0, 0, 1}));
    j.translation.times = j.scale.times = j.rotation.times;
    if (off_grid) j.translation.times = {0, 0.3f, 1};
    j.translation.values = {{0, 0, 0}, {0.1f, 0, 0}, {0, 0.1f, 0}};
    j.scale.values = {vec3(1), vec3(1.1f), vec3(0.9f)};
    c.tracks.push_back(j);
  }
  return c;
}

TEST(Systems, KeyGridFramesDoNotAllocate) {
  Scene s;
  const ClipData c = gridClip("keyed", 60);
  auto grid = s.clip(c);
  BindOptions q;
  q.quantize = true;
  auto quantized = std::make_shared<const AnimationClip>(AnimationClip::bind(c, *s.skeleton, q).value());
  ASSERT_TRUE(grid->keyGrid() && quantized->quantized());
  std::vector<Entity> es;
  for (int i = 0; i < 4; ++i) es.push_back(s.spawn(i % 2 ? grid : quantized));
  s.frame(0.016f);
  play(s.world.get<AnimationPlayer>(es[0]), grid, 0.1f);
  g_allocations = 0;
  g_counting = true;
  for (int f = 0; f < 20; ++f) s.frame(0.016f);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
}

// A layer stack of clips on a key grid or in channels (`off_grid`), the base too: what
// animateSkeletons writes is, bit for bit, each layer sampled into its AoS pose and blended
// by hand, and frames after the first do not allocate. Two entities, their layers in other
// orders and at other times: the SoA poses they share (one set per thread) carry nothing
// from one to the other.
void layersAreTheJobsByHand(bool off_grid) {
  Scene s;
  auto base = s.clip(gridClip("base", 60, {"bone0", "bone1"}, off_grid));
  auto over = s.clip(gridClip("over", -40, {"bone0", "bone1"}, off_grid));
  auto add = s.clip(gridClip("add", 25, {"bone1"}, off_grid));
  ASSERT_TRUE(base->keyGrid() != off_grid && over->keyGrid() != off_grid && add->keyGrid() != off_grid);
  const std::vector<float> mask = anim::buildJointMask(*s.skeleton, "bone1").value();
  Entity es[2];
  for (int k = 0; k < 2; ++k) {
    es[k] = s.spawn(base);
    AnimationLayers& layers = s.world.add<AnimationLayers>(es[k]);
    addLayer(layers, over, k ? 0.7f : 0.4f).mask = k ? mask : std::vector<float>();
    addLayer(layers, over, k ? 0.4f : 0.7f).mask = k ? std::vector<float>() : mask;
    addLayer(layers, add, 0.6f, LayerMode::additive);
    layers.layers[1].player.time = k ? 0.6f : 0.3f;
    s.world.get<AnimationPlayer>(es[k]).time = 0.2f * float(k);
  }
  s.frame(0.016f);
  g_allocations = 0;
  g_counting = true;
  for (int f = 0; f < 10; ++f) s.frame(0.05f);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  const SkeletonData& sk = *s.skeleton;
  auto sample = [&](const AnimationClip& c, float t) {
    std::vector<Trs> pose(sk.size());
    EXPECT_TRUE((anim::SamplingJob{&c, t, sk.rest, pose}.run()));
    return pose;
  };
  for (const Entity e : es) {
    const AnimationLayers& layers = s.world.get<AnimationLayers>(e);
    const std::vector<Trs> pb = sample(*base, s.world.get<AnimationPlayer>(e).time);
    const std::vector<Trs> p0 = sample(*over, layers.layers[0].player.time), p1 = sample(*over, layers.layers[1].player.time);
    const std::vector<Trs> p2 = sample(*add, layers.layers[2].player.time), ref = sample(*add, add->start());
    const anim::OverrideLayer o[] = {{pb, 1.0f, {}},
                                     {p0, layers.layers[0].weight, layers.layers[0].mask},
                                     {p1, layers.layers[1].weight, layers.layers[1].mask}};
    const anim::AdditiveLayer a[] = {{p2, ref, 0.6f, {}, add->animated()}};
    std::vector<Trs> by_hand(sk.size());
    anim::LayerBlendJob job;
    job.overrides = o;
    job.additives = a;
    job.rest = sk.rest;
    job.output = by_hand;
    ASSERT_TRUE(job.run());
    const Skeleton& skel = s.world.get<Skeleton>(e);
    EXPECT_EQ(std::memcmp(by_hand.data(), skel.local.data(), sizeof(Trs) * sk.size()), 0);
    EXPECT_GT(test::angleBetween(skel.local[1].rotation, pb[1].rotation), 1.0f);  // the layers moved bone1
  }
  EXPECT_NE(std::memcmp(s.world.get<Skeleton>(es[0]).local.data(), s.world.get<Skeleton>(es[1]).local.data(),
                        sizeof(Trs) * sk.size()),
            0);  // the two entities differ
}

// Key-grid layers are sampled inside LayerBlendJob (LayerClip).
TEST(Systems, KeyGridLayersAreSampledInTheBlend) { layersAreTheJobsByHand(false); }

// Layers in channels are sampled into SoA poses (SamplingJob::soa_output), which the blend reads.
TEST(Systems, ChannelLayersAreSampledIntoSoaPoses) { layersAreTheJobsByHand(true); }

// Morph weights sampled, crossfaded and overridden, without allocating.
TEST(Systems, MorphFramesDoNotAllocate) {
  Scene s;
  std::vector<MorphChannel> channels(8, MorphChannel{"t", 0.0f});
  ClipData c = test::bendClip(0, 90, "faces");
  for (std::int32_t i = 0; i < 4; ++i) c.weight_tracks.push_back({i, "t", {{0.0f, 1.0f}, {0.0f, 1.0f}, Interpolation::linear}});
  auto faces = s.clip(c);
  std::vector<Entity> es;
  for (int i = 0; i < 4; ++i) {
    es.push_back(s.spawn(faces));
    s.world.add<MorphWeights>(es.back(), makeMorphWeights(channels));
  }
  s.frame(0.016f);
  animateMorphs(s.world);
  play(s.world.get<AnimationPlayer>(es[0]), s.bend, 0.1f);
  s.world.get<MorphWeights>(es[1]).set(2, 0.7f);
  g_allocations = 0;
  g_counting = true;
  for (int f = 0; f < 20; ++f) {
    s.frame(0.016f);
    animateMorphs(s.world);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_FLOAT_EQ(s.world.get<MorphWeights>(es[1]).weights[2], 0.7f);
}

// Slides bone0 +Z 1.2 over the 1 s loop (root motion) while bending bone1.
ClipData slideClip() {
  ClipData c = test::bendClip(10, 50, "slide");
  JointTrack root;
  root.name = "bone0";
  root.translation.times = {0, 1};
  root.translation.values = {{0, 0, 0}, {0, 0, 1.2f}};
  c.tracks.push_back(root);
  return c;
}

// A stack of 8 layers, all four kinds (override, masked override, additive, additive with
// a reference clip), with root motion, allocates nothing after its first frame.
TEST(Systems, LayersAndRootMotionFramesDoNotAllocate) {
  Scene s;
  auto slide = s.clip(slideClip());
  auto other = s.clip(test::bendClip(-40, 10, "other"));
  std::vector<Entity> es;
  for (int i = 0; i < 4; ++i) {
    es.push_back(s.spawn(slide));
    AnimationLayers& layers = s.world.add<AnimationLayers>(es.back());
    addLayer(layers, other, 0.5f);
    addLayer(layers, s.bend, 0.7f).mask = anim::buildJointMask(*s.skeleton, "bone1").value();
    addLayer(layers, other, 0.6f, LayerMode::additive);
    AnimationLayer& ref = addLayer(layers, slide, 0.4f, LayerMode::additive);
    ref.reference_clip = other;
    ref.reference_time = 0.25f;
    for (int k = 0; k < 4; ++k) addLayer(layers, s.bend, 0.1f * float(k));  // 8 layers, one at weight 0
    s.world.add<RootMotion>(es.back());
  }
  s.frame(0.016f);
  play(s.world.get<AnimationPlayer>(es[0]), other, 0.1f);  // crossfades in flight, base and layer
  play(s.world.get<AnimationLayers>(es[1]).layers[0].player, slide, 0.1f);
  g_allocations = 0;
  g_counting = true;
  for (int f = 0; f < 100; ++f) s.frame(0.016f);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(s.world.get<Transform>(es[2]).translation.z, 1.0f);  // root motion ran
}
#endif

// Layers of weight 0 (up to the 8 a stack supports) leave the base exactly as it is;
// a masked layer changes its subtree only.
TEST(Systems, LayersAtWeightZeroAreTheBaseAndAMaskKeepsTheRest) {
  Scene s;
  auto other = s.clip(test::bendClip(-40, 10, "other"));
  Entity plain = s.spawn(s.bend);
  Entity stacked = s.spawn(s.bend);
  AnimationLayers& layers = s.world.add<AnimationLayers>(stacked);
  for (int k = 0; k < 8; ++k) addLayer(layers, other, 0.0f, k % 2 ? LayerMode::additive : LayerMode::override);
  for (int f = 0; f < 10; ++f) {
    s.frame(0.05f);
    const Skeleton& a = s.world.get<Skeleton>(plain);
    const Skeleton& b = s.world.get<Skeleton>(stacked);
    ASSERT_EQ(std::memcmp(a.local.data(), b.local.data(), sizeof(Trs) * 2), 0);
    ASSERT_EQ(std::memcmp(a.model.data(), b.model.data(), sizeof(mat4) * 2), 0);
  }
  // bone0 only: a layer animating bone0 and bone1, masked to bone0's subtree minus bone1.
  ClipData both = test::bendClip(0, 0, "both");
  both.tracks.push_back(test::rotationTrack("bone0", test::rotations({0, 1}, {20, 60}, {1, 0, 0})));
  layers.layers[3].player.clip = s.clip(both);
  layers.layers[3].weight = 0.8f;
  const std::vector<std::string> ex = {"bone1"};
  layers.layers[3].mask = anim::buildJointMask(*s.skeleton, "bone0", ex).value();
  s.frame(0.05f);
  const Skeleton& a = s.world.get<Skeleton>(plain);
  const Skeleton& b = s.world.get<Skeleton>(stacked);
  EXPECT_EQ(std::memcmp(&a.local[1], &b.local[1], sizeof(Trs)), 0);  // bone1: the base, bit for bit
  EXPECT_GT(test::angleBetween(a.local[0].rotation, b.local[0].rotation), 1.0f);
}

MorphWeights twoChannels() { return makeMorphWeights({{"smile", 0.25f}, {"blink", 0.0f}}); }

ClipData smileClip() {
  ClipData c = test::bendClip(0, 0, "smile");
  c.weight_tracks.push_back({0, "smile", {{0.0f, 1.0f}, {0.0f, 1.0f}, Interpolation::linear}});
  return c;
}

TEST(Systems, MorphWeightsFollowTheClipAndTheDefaults) {
  Scene s;
  Entity e = s.spawn(s.clip(smileClip()));
  s.world.add<MorphWeights>(e, twoChannels());
  s.frame(0.5f);
  animateMorphs(s.world);
  const MorphWeights& w = s.world.get<MorphWeights>(e);
  EXPECT_FLOAT_EQ(w.weights[0], 0.5f);
  EXPECT_FLOAT_EQ(w.weights[1], 0.0f);  // no track: the default
  play(s.world.get<AnimationPlayer>(e), nullptr, 0.0f);
  s.frame(0.1f);
  animateMorphs(s.world);
  EXPECT_FLOAT_EQ(w.weights[0], 0.25f);  // no clip: the default
}

TEST(Systems, MorphWeightsCrossfadeToAClipWithoutWeightTracks) {
  Scene s;
  Entity e = s.spawn(s.clip(smileClip()));
  s.world.add<MorphWeights>(e, twoChannels());
  s.frame(1.0f - 1e-4f);  // smile ~1 at the end of the clip
  animateMorphs(s.world);
  const MorphWeights& w = s.world.get<MorphWeights>(e);
  EXPECT_NEAR(w.weights[0], 1.0f, 1e-3f);
  AnimationPlayer& p = s.world.get<AnimationPlayer>(e);
  p.loop = false;
  play(p, s.bend, 1.0f);  // bend has no weight tracks: smile fades to its default 0.25
  s.frame(0.5f);
  animateMorphs(s.world);
  EXPECT_NEAR(w.weights[0], 0.5f * 1.0f + 0.5f * 0.25f, 1e-3f);
  s.frame(0.25f);
  animateMorphs(s.world);
  EXPECT_NEAR(w.weights[0], 0.25f * 1.0f + 0.75f * 0.25f, 1e-3f);
  s.frame(0.5f);  // fade over
  animateMorphs(s.world);
  EXPECT_FLOAT_EQ(w.weights[0], 0.25f);
}

TEST(Systems, MorphOverridesWinOverTheClip) {
  Scene s;
  Entity e = s.spawn(s.clip(smileClip()));
  s.world.add<MorphWeights>(e, twoChannels());
  MorphWeights& w = s.world.get<MorphWeights>(e);
  w.set(0, 1.5f);
  w.set(7, 1.0f);  // out of range: ignored
  s.frame(0.5f);
  animateMorphs(s.world);
  EXPECT_FLOAT_EQ(w.weights[0], 1.5f);
  w.clear(0);
  animateMorphs(s.world);
  EXPECT_FLOAT_EQ(w.weights[0], 0.5f);
}

}  // namespace
}  // namespace ossa
