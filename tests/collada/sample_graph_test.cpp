// The sample's animation graph (assets/character.graph.json) on the sample
// character: idle, walk and run (assets/character_run.dae, a clip file bound by
// joint name) blended by `speed`, and wave as an upper-body layer by `wave`.
#include <filesystem>

#include "collada/collada_test_support.hpp"
#include "ossa/anim/anim_graph_json.hpp"
#include "ossa/anim/anim_graph_system.hpp"
#include "ossa/anim/systems.hpp"

namespace ossa::test {
namespace {

const std::filesystem::path kAssets = std::filesystem::path(OSSA_SOURCE_DIR) / "assets";

struct Sample {
  std::shared_ptr<const SkeletonData> skeleton;
  std::vector<std::shared_ptr<const AnimationClip>> clips;

  Sample() {
    ImportOptions o;
    o.load_images = false;
    auto model = importFile(kAssets / "character.dae", o);
    auto run = importFile(kAssets / "character_run.dae", o);
    EXPECT_TRUE(model.ok() && run.ok());
    if (!model.ok() || !run.ok()) return;
    skeleton = std::make_shared<const SkeletonData>(model->skeleton);
    for (const ClipData& c : model->clips) clips.push_back(bind(c));
    for (const ClipData& c : run->clips) clips.push_back(bind(c));
  }
  std::shared_ptr<const AnimationClip> bind(const ClipData& c) const {
    return std::make_shared<const AnimationClip>(AnimationClip::bind(c, *skeleton).value());
  }
};

TEST(SampleGraph, TheRunClipFileBindsToTheSampleByJointName) {
  Sample s;
  ASSERT_EQ(s.clips.size(), 4u);
  const AnimationClip& run = *s.clips[3];
  EXPECT_EQ(run.name(), "run");
  EXPECT_FLOAT_EQ(run.duration(), 0.7f);
  EXPECT_EQ(run.animatedCount(), s.clips[1]->animatedCount()) << "every joint the walk animates";
}

TEST(SampleGraph, SpeedBlendsIdleWalkAndRunAndWaveIsAnUpperBodyLayer) {
  Sample s;
  ASSERT_TRUE(s.skeleton);
  auto graph = loadAnimGraph(kAssets / "character.graph.json", s.clips, *s.skeleton);
  ASSERT_TRUE(graph.ok()) << graph.error().str();
  World world;
  Entity e = world.create();
  world.add<Skeleton>(e, makeSkeleton(s.skeleton));
  world.add<AnimationPlayer>(e);
  AnimGraphInstance& inst = world.add<AnimGraphInstance>(e, makeAnimGraphInstance(graph.value()));
  EXPECT_EQ(currentStateName(inst), "idle");
  ASSERT_TRUE(setParameter(inst, "speed", 2.7f));
  ASSERT_TRUE(setParameter(inst, "wave", 1.0f));
  for (int f = 0; f < 30; ++f) {  // half a second: the crossfade to locomotion is over
    advancePlayers(world, 1.0f / 60);
    updateAnimGraphs(world, 1.0f / 60);
    animateSkeletons(world);
  }
  EXPECT_EQ(currentStateName(inst), "locomotion");
  const AnimationPlayer& base = world.get<AnimationPlayer>(e);
  const AnimationLayers& layers = world.get<AnimationLayers>(e);
  EXPECT_EQ(base.clip->name(), "walk");
  EXPECT_NEAR(layers.base_weight, 0.5f, 1e-5f);  // 2.7 is half-way from walk (1.4) to run (4)
  ASSERT_GE(layers.layers.size(), 2u);
  EXPECT_EQ(layers.layers[0].player.clip->name(), "run");
  EXPECT_NEAR(layers.layers[0].weight, 0.5f, 1e-5f);
  const AnimationLayer& wave = layers.layers[1];
  EXPECT_EQ(wave.player.clip->name(), "wave");
  EXPECT_FLOAT_EQ(wave.weight, 1.0f);
  const SkeletonData& sk = *s.skeleton;
  for (const char* upper : {"chest", "neck", "head", "upperarm_R", "lowerarm_L"})
    EXPECT_EQ(wave.mask[static_cast<std::size_t>(sk.find(upper))], 1.0f) << upper;
  for (const char* lower : {"root", "thigh_L", "shin_R", "foot_L"})
    EXPECT_EQ(wave.mask[static_cast<std::size_t>(sk.find(lower))], 0.0f) << lower;
  const float walk_phase = (base.time - base.clip->start()) / base.clip->duration();
  const AnimationPlayer& run = layers.layers[0].player;
  EXPECT_NEAR((run.time - run.clip->start()) / run.clip->duration(), walk_phase, 1e-5f) << "walk and run in phase";
  for (const mat4& m : world.get<Skeleton>(e).model) EXPECT_TRUE(std::isfinite(m[3][1]));
}

}  // namespace
}  // namespace ossa::test
