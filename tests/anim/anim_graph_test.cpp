// The animation graph on an entity: blend-space weights into the player and
// layer slots, phase synchronisation, the state machine's transitions,
// crossfades and sync, parameters, hot replacement and allocation-free frames.
#include "ossa/anim/anim_graph_system.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "anim/alloc_count.hpp"
#include "anim/graph_fixture.hpp"
#include "ossa/anim/blend_job.hpp"
#include "ossa/anim/sampling_job.hpp"
#include "ossa/anim/systems.hpp"

namespace ossa {
namespace {

constexpr const char* kLocomotion = R"({
  "parameters": [{"name": "speed", "min": 0, "max": 4, "default": 0}],
  "states": [{"name": "move", "blend1d": {"parameter": "speed",
              "points": [{"clip": "walk", "at": 0}, {"clip": "run", "at": 1}]}}]
})";

/// The graph's output: the base player and the layers, as one list of (player, weight).
struct Slots {
  AnimationPlayer player;
  AnimationLayers layers;
  void write(const AnimGraphInstance& inst) { writeAnimGraph(inst, player, layers); }
  /// The player playing clip `name` with a non-zero weight, null when none.
  const AnimationPlayer* find(std::string_view name, float* weight = nullptr) const {
    if (player.clip && player.clip->name() == name && layers.base_weight > 0.0f) {
      if (weight) *weight = layers.base_weight;
      return &player;
    }
    for (const AnimationLayer& l : layers.layers)
      if (l.player.clip && l.player.clip->name() == name && l.weight > 0.0f) {
        if (weight) *weight = l.weight;
        return &l.player;
      }
    return nullptr;
  }
  float weight(std::string_view name) const {
    float w = 0.0f;
    return find(name, &w) ? w : 0.0f;
  }
};

TEST(AnimGraph, BlendSpaceWeightsGoToThePlayerAndTheLayers) {
  test::GraphFixture fx;
  AnimGraphInstance inst = makeAnimGraphInstance(fx.graph(kLocomotion));
  ASSERT_TRUE(inst.graph);
  EXPECT_EQ(inst.graph->slot_count, 2u);
  Slots s;
  ASSERT_TRUE(setParameter(inst, "speed", 0.25f));
  advanceAnimGraph(inst, 0.0f);
  s.write(inst);
  ASSERT_EQ(s.layers.layers.size(), 1u);
  EXPECT_EQ(s.player.clip->name(), "walk");
  EXPECT_FLOAT_EQ(s.layers.base_weight, 0.75f);
  EXPECT_EQ(s.layers.layers[0].player.clip->name(), "run");
  EXPECT_FLOAT_EQ(s.layers.layers[0].weight, 0.25f);
  EXPECT_EQ(s.layers.layers[0].mode, LayerMode::override);
  EXPECT_FALSE(s.player.playing);
  EXPECT_FALSE(s.layers.layers[0].player.playing);
  setParameter(inst, "speed", 3.0f);  // beyond the last point: run alone
  s.write(inst);
  EXPECT_EQ(s.player.clip->name(), "run");
  EXPECT_FLOAT_EQ(s.layers.base_weight, 1.0f);
  EXPECT_EQ(s.layers.layers[0].weight, 0.0f);
  EXPECT_EQ(s.layers.layers[0].player.clip, nullptr);
}

TEST(AnimGraph, PhaseSyncKeepsClipsOfDifferentLengthsAtOnePhase) {
  test::GraphFixture fx;
  AnimGraphInstance inst = makeAnimGraphInstance(fx.graph(kLocomotion));
  ASSERT_TRUE(inst.graph);
  Slots s;
  const float dt = 0.01f;
  float phase = 0.0f, walk_time = 0.0f;
  for (int f = 0; f < 400; ++f) {
    const float speed = f < 200 ? f / 199.0f : (399 - f) / 199.0f;  // sweeps 0 -> 1 -> 0
    setParameter(inst, "speed", speed);
    advanceAnimGraph(inst, dt);
    s.write(inst);
    const float cycle = (1.0f - speed) * 1.0f + speed * 2.0f;  // walk 1 s, run 2 s
    phase = std::fmod(phase + dt / cycle, 1.0f);
    ASSERT_NEAR(inst.phases[0], phase, 1e-4f) << "frame " << f;
    float weights = 0.0f;
    for (const char* name : {"walk", "run"}) {
      float w = 0.0f;
      const AnimationPlayer* p = s.find(name, &w);
      if (!p) continue;
      weights += w;
      EXPECT_NEAR(test::phaseOf(*p), inst.phases[0], 1e-5f) << name << " at frame " << f;
      EXPECT_NEAR(p->advanced, dt / cycle * p->clip->duration(), 1e-5f) << name << " at frame " << f;
    }
    EXPECT_NEAR(weights, 1.0f, 1e-6f);
    // No jump: walk's clip time moves by its share of the cycle, never more than dt.
    const float t = inst.phases[0] * 1.0f;
    float moved = t - walk_time;
    if (moved < 0.0f) moved += 1.0f;
    EXPECT_LE(moved, dt + 1e-5f) << "frame " << f;
    walk_time = t;
  }
}

TEST(AnimGraph, BlendedPoseOfSyncedClipsIsTheCommonPhasePose) {
  // Every fixture clip turns bone1 0 -> 90 degrees over its duration: at one
  // phase all give the same pose, so the blend (here BlendJob, the normalised
  // override blend of two slots) is that pose whatever the weights.
  test::GraphFixture fx;
  AnimGraphInstance inst = makeAnimGraphInstance(fx.graph(kLocomotion));
  ASSERT_TRUE(inst.graph);
  setParameter(inst, "speed", 0.3f);
  Slots s;
  std::vector<Trs> a(2), b(2), out(2);
  for (int f = 0; f < 50; ++f) {
    advanceAnimGraph(inst, 0.037f);
    s.write(inst);
    const AnimationLayer& run = s.layers.layers[0];
    anim::SamplingJob{s.player.clip.get(), s.player.time, fx.skeleton.rest, a}.run();
    anim::SamplingJob{run.player.clip.get(), run.player.time, fx.skeleton.rest, b}.run();
    anim::BlendJob{a, b, run.weight / (run.weight + s.layers.base_weight), out}.run();
    const quat want = test::axisAngle(90.0f * inst.phases[0], {0, 0, 1});
    EXPECT_LT(test::angleBetween(out[1].rotation, want), 0.01f) << "frame " << f;
  }
}

TEST(AnimGraph, TwoDBlendSpaceGivesAPointsClipAloneAndBlendsInside) {
  test::GraphFixture fx;
  AnimGraphInstance inst = makeAnimGraphInstance(fx.graph(R"({
    "parameters": [{"name": "x", "min": -1, "max": 1}, {"name": "speed", "min": 0, "max": 4}],
    "states": [{"name": "plane", "blend2d": {"parameters": ["x", "speed"], "points": [
      {"clip": "idle", "at": [0, 0]}, {"clip": "walk", "at": [-1, 2]}, {"clip": "run", "at": [1, 2]},
      {"clip": "wave", "at": [0, 4]}]}}]})"));
  ASSERT_TRUE(inst.graph);
  EXPECT_EQ(inst.graph->slot_count, 3u);
  Slots s;
  setParameter(inst, "x", 1.0f);
  setParameter(inst, "speed", 2.0f);
  s.write(inst);
  EXPECT_EQ(s.player.clip->name(), "run");
  EXPECT_FLOAT_EQ(s.layers.base_weight, 1.0f);
  EXPECT_EQ(s.weight("idle") + s.weight("walk") + s.weight("wave"), 0.0f);
  setParameter(inst, "x", 0.2f);
  setParameter(inst, "speed", 1.5f);
  s.write(inst);
  const float sum = s.weight("idle") + s.weight("walk") + s.weight("run") + s.weight("wave");
  EXPECT_NEAR(sum, 1.0f, 1e-5f);
  // Barycentric: the weighted points give back (0.2, 1.5).
  const float x = -1.0f * s.weight("walk") + 1.0f * s.weight("run");
  const float y = 2.0f * (s.weight("walk") + s.weight("run")) + 4.0f * s.weight("wave");
  EXPECT_NEAR(x, 0.2f, 1e-5f);
  EXPECT_NEAR(y, 1.5f, 1e-5f);
}

constexpr const char* kMachine = R"({
  "parameters": [{"name": "speed", "min": 0, "max": 4}, {"name": "wave", "min": 0, "max": 1}],
  "states": [
    {"name": "idle", "clip": "idle"},
    {"name": "walk", "clip": "walk"},
    {"name": "run", "clip": "run"},
    {"name": "greet", "clip": "wave", "loop": false}],
  "transitions": [
    {"from": "idle", "to": "walk", "conditions": [{"parameter": "speed", "op": ">", "value": 0.5}], "duration": 0.4},
    {"from": "walk", "to": "run", "conditions": [{"parameter": "speed", "op": ">=", "value": 2}], "duration": 0.2, "sync": true},
    {"from": "walk", "to": "idle", "conditions": [{"parameter": "speed", "op": "<=", "value": 0.5}], "duration": 0},
    {"from": "*", "to": "greet", "conditions": [{"parameter": "wave", "op": "==", "value": 1}], "duration": 0},
    {"from": "greet", "to": "idle", "at_end": true, "duration": 0.5}]
})";

TEST(AnimGraph, TransitionOnAConditionCrossfadesOverItsDuration) {
  test::GraphFixture fx;
  AnimGraphInstance inst = makeAnimGraphInstance(fx.graph(kMachine));
  ASSERT_TRUE(inst.graph);
  Slots s;
  advanceAnimGraph(inst, 0.1f);
  EXPECT_EQ(currentStateName(inst), "idle");
  EXPECT_EQ(targetStateName(inst), "");
  setParameter(inst, "speed", 1.0f);
  advanceAnimGraph(inst, 0.1f);  // fires: the crossfade starts at 0
  EXPECT_EQ(currentStateName(inst), "idle");
  EXPECT_EQ(targetStateName(inst), "walk");
  EXPECT_FLOAT_EQ(transitionProgress(inst), 0.0f);
  advanceAnimGraph(inst, 0.1f);
  s.write(inst);
  EXPECT_NEAR(transitionProgress(inst), 0.25f, 1e-6f);
  EXPECT_NEAR(s.weight("idle"), 0.75f, 1e-6f);
  EXPECT_NEAR(s.weight("walk"), 0.25f, 1e-6f);
  EXPECT_NEAR(s.find("walk")->time, 0.1f, 1e-6f) << "the target starts at phase 0 without sync";
  setParameter(inst, "speed", 0.0f);  // no interruption while fading
  advanceAnimGraph(inst, 0.2f);
  EXPECT_EQ(targetStateName(inst), "walk");
  EXPECT_NEAR(transitionProgress(inst), 0.75f, 1e-6f);
  setParameter(inst, "speed", 1.0f);
  advanceAnimGraph(inst, 0.1f);  // 0.4 s: the crossfade is over
  s.write(inst);
  EXPECT_EQ(currentStateName(inst), "walk");
  EXPECT_EQ(targetStateName(inst), "");
  EXPECT_EQ(s.player.clip->name(), "walk");
  EXPECT_FLOAT_EQ(s.layers.base_weight, 1.0f);
  EXPECT_EQ(s.weight("idle"), 0.0f);
  setParameter(inst, "speed", 0.2f);
  advanceAnimGraph(inst, 0.01f);  // duration 0: a cut
  EXPECT_EQ(currentStateName(inst), "idle");
  EXPECT_EQ(targetStateName(inst), "");
}

TEST(AnimGraph, SyncStartsTheTargetAtTheSourcePhase) {
  test::GraphFixture fx;
  AnimGraphInstance inst = makeAnimGraphInstance(fx.graph(kMachine));
  ASSERT_TRUE(inst.graph);
  inst.state = findState(*inst.graph, "walk");
  setParameter(inst, "speed", 1.0f);  // stays in walk
  advanceAnimGraph(inst, 0.3f);       // walk (1 s) at phase 0.3
  ASSERT_EQ(currentStateName(inst), "walk");
  setParameter(inst, "speed", 2.5f);
  advanceAnimGraph(inst, 0.0f);
  ASSERT_EQ(targetStateName(inst), "run");
  Slots s;
  s.write(inst);
  ASSERT_EQ(s.layers.layers[0].player.clip->name(), "run");  // weight 0 at the start of the fade
  EXPECT_NEAR(s.layers.layers[0].player.time, 3.0f + 0.3f * 2.0f, 1e-5f) << "run (2 s from 3 s) starts at phase 0.3";
  EXPECT_NEAR(s.player.time, 0.3f, 1e-5f);
}

TEST(AnimGraph, TransitionAtAClipEndAndFromAnyState) {
  test::GraphFixture fx;
  AnimGraphInstance inst = makeAnimGraphInstance(fx.graph(kMachine));
  ASSERT_TRUE(inst.graph);
  setParameter(inst, "wave", 1.0f);
  advanceAnimGraph(inst, 0.1f);  // "*" -> greet, at once
  EXPECT_EQ(currentStateName(inst), "greet");
  setParameter(inst, "wave", 0.0f);
  Slots s;
  for (int f = 0; f < 9; ++f) advanceAnimGraph(inst, 0.1f);  // wave is 1 s and does not loop: at 0.9
  EXPECT_EQ(currentStateName(inst), "greet");
  EXPECT_EQ(targetStateName(inst), "");
  advanceAnimGraph(inst, 0.15f);  // reaches its end: at_end fires
  s.write(inst);
  EXPECT_EQ(targetStateName(inst), "idle");
  EXPECT_FLOAT_EQ(s.player.time, 1.0f) << "a clip that does not loop holds its end";
  EXPECT_FALSE(s.player.loop);
  EXPECT_NEAR(s.player.advanced, 0.1f, 1e-5f) << "the clamped move";
}

TEST(AnimGraph, AtEndOfALoopingStateFiresWhenItWraps) {
  test::GraphFixture fx;
  AnimGraphInstance inst = makeAnimGraphInstance(fx.graph(R"({
    "states": [{"name": "a", "clip": "walk"}, {"name": "b", "clip": "idle"}],
    "transitions": [{"from": "a", "to": "b", "at_end": true, "duration": 0}]})"));
  ASSERT_TRUE(inst.graph);
  for (int f = 0; f < 9; ++f) advanceAnimGraph(inst, 0.1f);
  EXPECT_EQ(currentStateName(inst), "a");
  advanceAnimGraph(inst, 0.2f);  // 1.1 s: walk wrapped
  EXPECT_EQ(currentStateName(inst), "b");
}

TEST(AnimGraph, LayerStackStateWritesAMaskedWeightedLayer) {
  test::GraphFixture fx;
  AnimGraphInstance inst = makeAnimGraphInstance(fx.graph(R"({
    "parameters": [{"name": "speed", "min": 0, "max": 1}, {"name": "wave", "min": 0, "max": 1, "default": 0.5}],
    "states": [{"name": "move", "blend1d": {"parameter": "speed", "points": [{"clip": "walk", "at": 0}, {"clip": "run", "at": 1}]},
                "layers": [{"clip": "wave", "mask": "bone1", "weight": 0.8, "weight_parameter": "wave"},
                           {"clip": "idle", "mode": "additive", "weight": 0.5}]}]})"));
  ASSERT_TRUE(inst.graph);
  EXPECT_EQ(inst.graph->slot_count, 4u);
  setParameter(inst, "speed", 0.5f);
  advanceAnimGraph(inst, 0.25f);
  Slots s;
  s.write(inst);
  ASSERT_EQ(s.layers.layers.size(), 3u);
  const AnimationLayer& wave = s.layers.layers[1];
  EXPECT_EQ(wave.player.clip->name(), "wave");
  EXPECT_FLOAT_EQ(wave.weight, 0.4f);
  EXPECT_EQ(wave.mode, LayerMode::override);
  EXPECT_EQ(wave.mask, (std::vector<float>{0.0f, 1.0f}));
  EXPECT_NEAR(wave.player.time, 0.25f, 1e-6f) << "a layer keeps its own phase";
  const AnimationLayer& add = s.layers.layers[2];
  EXPECT_EQ(add.player.clip->name(), "idle");
  EXPECT_EQ(add.mode, LayerMode::additive);
  EXPECT_FLOAT_EQ(add.weight, 0.5f);
  EXPECT_TRUE(add.mask.empty());
}

TEST(AnimGraph, AdvancedSumsToTheClipSecondsPlayed) {
  test::GraphFixture fx;
  AnimGraphInstance inst = makeAnimGraphInstance(fx.graph(R"({"states": [{"name": "a", "clip": "walk"}]})"));
  ASSERT_TRUE(inst.graph);
  Slots s;
  float sum = 0.0f;
  for (int f = 0; f < 30; ++f) {
    advanceAnimGraph(inst, 0.1f);
    s.write(inst);
    sum += s.player.advanced;
  }
  EXPECT_NEAR(sum, 3.0f, 1e-4f) << "unwrapped: three loops of the 1 s clip";
  EXPECT_NEAR(s.player.time, 0.0f, 1e-4f);
}

TEST(AnimGraph, ParametersClampAndUnknownNamesAreRefused) {
  test::GraphFixture fx;
  AnimGraphInstance inst = makeAnimGraphInstance(fx.graph(kMachine));
  ASSERT_TRUE(inst.graph);
  EXPECT_TRUE(setParameter(inst, "speed", 9.0f));
  EXPECT_FLOAT_EQ(parameter(inst, "speed"), 4.0f);
  EXPECT_TRUE(setParameter(inst, "speed", -1.0f));
  EXPECT_FLOAT_EQ(parameter(inst, "speed"), 0.0f);
  EXPECT_FALSE(setParameter(inst, "sped", 1.0f));
  EXPECT_FALSE(setParameter(inst, "speed", std::nanf("")));
  EXPECT_FLOAT_EQ(parameter(inst, "sped", -7.0f), -7.0f);
}

TEST(AnimGraph, ReplacingTheGraphKeepsParametersAndStateByName) {
  test::GraphFixture fx;
  AnimGraphInstance inst = makeAnimGraphInstance(fx.graph(kMachine));
  ASSERT_TRUE(inst.graph);
  inst.state = findState(*inst.graph, "walk");
  setParameter(inst, "speed", 1.0f);
  advanceAnimGraph(inst, 0.25f);
  replaceAnimGraph(inst, fx.graph(R"({
    "parameters": [{"name": "speed", "min": 0, "max": 0.5}],
    "states": [{"name": "idle", "clip": "idle"}, {"name": "walk", "clip": "walk"}]})"));
  EXPECT_EQ(currentStateName(inst), "walk");
  EXPECT_FLOAT_EQ(parameter(inst, "speed"), 0.5f) << "clamped to the new range";
  EXPECT_NEAR(inst.phases[inst.graph->states[1].phase_offset], 0.25f, 1e-6f);
}

#if !defined(__SANITIZE_ADDRESS__)
TEST(AnimGraph, FramesAfterTheFirstDoNotAllocate) {
  test::GraphFixture fx;
  auto graph = fx.graph(kMachine);
  auto loco = fx.graph(kLocomotion);
  ASSERT_TRUE(graph && loco);
  World world;
  auto skeleton = std::make_shared<const SkeletonData>(fx.skeleton);
  for (int i = 0; i < 4; ++i) {
    Entity e = world.create();
    world.add<Skeleton>(e, makeSkeleton(skeleton));
    world.add<AnimationPlayer>(e);
    world.add<AnimGraphInstance>(e, makeAnimGraphInstance(i % 2 ? graph : loco));
  }
  const auto frame = [&](float dt) {
    advancePlayers(world, dt);
    updateAnimGraphs(world, dt);
    animateSkeletons(world);
  };
  frame(0.016f);
  test::g_allocations = 0;
  test::g_counting = true;
  for (int f = 0; f < 60; ++f) {
    for (auto [e, inst] : world.view<AnimGraphInstance>()) {
      (void)e;
      setParameter(inst, "speed", static_cast<float>(f % 30) / 10.0f);  // crossfades and blends
    }
    frame(0.016f);
  }
  test::g_counting = false;
  EXPECT_EQ(test::g_allocations.load(), 0);
}
#endif

}  // namespace
}  // namespace ossa
