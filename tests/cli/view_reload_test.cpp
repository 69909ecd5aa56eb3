// The viewer's drop and --watch logic (app/view_reload.cpp) driven without a
// window: CPU-only models (gpu == nullptr), the same functions the frame loop calls.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "assets/temp_dir.hpp"
#include "anim_args.hpp"
#include "ossa/anim/anim_graph_system.hpp"
#include "view_reload.hpp"

namespace ossa::app {
namespace {

namespace fs = std::filesystem;
const fs::path kAssets = fs::path(OSSA_SOURCE_DIR) / "assets";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Writes `text` to `p` with a modification time later than the one it had.
void rewrite(const fs::path& p, const std::string& text) {
  std::error_code ec;
  const auto before = fs::last_write_time(p, ec);
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
  if (!ec) fs::last_write_time(p, before + std::chrono::seconds(2));
}

/// The sample with its geometry, skin and mesh instance cut out: clips only.
std::string clipsOnly() {
  std::string t = slurp(kAssets / "character.dae");
  for (const char* tag : {"library_geometries", "library_controllers", "instance_controller"}) {
    const auto a = t.find(std::string("<") + tag), b = t.find(std::string("</") + tag + ">");
    if (a != std::string::npos && b != std::string::npos) t.erase(a, b + std::string(tag).size() + 3 - a);
  }
  return t;
}

struct Fixture {
  test::TempDir dir;
  fs::path model;
  ViewSource src;
  ViewState s;
  Fixture() {
    model = dir / "character.dae";
    fs::copy_file(kAssets / "character.dae", model);
    fs::copy_file(kAssets / "character.png", dir / "character.png");
    src.models = {model.string()};
    EXPECT_TRUE(loadView(src, s, false).ok());
  }
};

TEST(ViewReload, FirstLoadShowsTheModelItsMaterialsAndStamps) {
  Fixture f;
  ASSERT_EQ(f.s.models.size(), 1u);
  EXPECT_EQ(f.s.model_names, std::vector<std::string>{"character.dae"});
  ASSERT_EQ(f.s.materials.size(), 1u);
  EXPECT_NE(f.s.materials[0].find("character.png"), std::string::npos) << f.s.materials[0];
  EXPECT_EQ(f.s.characters.size(), 1u);
  ASSERT_NE(currentClip(f.s), nullptr);
  EXPECT_EQ(currentClip(f.s)->name(), "idle");
  EXPECT_FALSE(shownFilesChanged(f.src));
  EXPECT_FALSE(reloadIfChanged(f.src, f.s));
}

TEST(ViewReload, ChangedFileIsReimportedKeepingCameraClipAndTime) {
  Fixture f;
  f.s.orbit.yaw = 1.23f;
  f.s.orbit.distance = 7.5f;
  selectClip(f.s, 2);  // wave, 4 .. 6 s
  setPlaying(f.s, false);
  setTime(f.s, 5.25f);
  const auto before = f.s.models[0];
  rewrite(f.model, slurp(f.model));
  EXPECT_TRUE(shownFilesChanged(f.src));
  ASSERT_TRUE(reloadIfChanged(f.src, f.s));
  EXPECT_NE(f.s.models[0], before) << "a new import";
  EXPECT_FLOAT_EQ(f.s.orbit.yaw, 1.23f);
  EXPECT_FLOAT_EQ(f.s.orbit.distance, 7.5f);
  ASSERT_NE(currentClip(f.s), nullptr);
  EXPECT_EQ(currentClip(f.s)->name(), "wave");
  EXPECT_FLOAT_EQ(currentTime(f.s), 5.25f);
  EXPECT_FALSE(f.s.playing);
  EXPECT_TRUE(f.s.reload_error.empty());
  EXPECT_FALSE(reloadIfChanged(f.src, f.s)) << "once per change";
}

TEST(ViewReload, BrokenReimportKeepsTheLastGoodModelAndSaysWhy) {
  Fixture f;
  const auto good = f.s.models[0];
  const std::string text = slurp(f.model);
  rewrite(f.model, text.substr(0, text.size() / 2));
  EXPECT_FALSE(reloadIfChanged(f.src, f.s));
  EXPECT_EQ(f.s.models[0], good);
  EXPECT_EQ(f.s.characters.size(), 1u);
  EXPECT_NE(f.s.reload_error.find("character.dae"), std::string::npos) << f.s.reload_error;
  EXPECT_FALSE(reloadIfChanged(f.src, f.s)) << "not retried until the file changes again";
  rewrite(f.model, text);
  EXPECT_TRUE(reloadIfChanged(f.src, f.s));
  EXPECT_TRUE(f.s.reload_error.empty());
}

TEST(ViewReload, DroppedModelsReplaceTheScene) {
  Fixture f;
  f.s.orbit.yaw = 2.0f;
  const fs::path other = f.dir / "poly.dae";
  fs::copy_file(kAssets / "character_polylist.dae", other);
  ASSERT_TRUE(dropFiles(f.src, f.s, {other.string(), f.model.string()}));
  EXPECT_EQ(f.s.model_names, (std::vector<std::string>{"poly.dae", "character.dae"}));
  EXPECT_EQ(f.s.characters.size(), 2u);
  EXPECT_FLOAT_EQ(f.s.orbit.yaw, f.s.home.yaw) << "a new scene is framed anew";
  EXPECT_EQ(f.src.models.size(), 2u);
  // Both are watched now.
  rewrite(other, slurp(other));
  EXPECT_TRUE(reloadIfChanged(f.src, f.s));
}

TEST(ViewReload, DroppedClipFileAddsClipsToMatchingCharacters) {
  Fixture f;
  const fs::path clips = f.dir / "more_clips.dae";
  std::ofstream(clips) << clipsOnly();
  f.s.orbit.yaw = 0.4f;
  ASSERT_TRUE(dropFiles(f.src, f.s, {clips.string()}));
  EXPECT_EQ(f.s.model_names, std::vector<std::string>{"character.dae"}) << "the model stays";
  EXPECT_EQ(f.s.models[0]->clips.size(), 6u) << "3 of its own and 3 from the clip file";
  EXPECT_FLOAT_EQ(f.s.orbit.yaw, 0.4f) << "the view is kept";
  EXPECT_EQ(f.src.clip_files, std::vector<std::string>{clips.string()});
}

TEST(ViewReload, FailedDropKeepsTheScene) {
  Fixture f;
  const auto good = f.s.models[0];
  const fs::path broken = f.dir / "broken.dae";
  std::ofstream(broken) << "<COLLADA><library_geometries>";
  EXPECT_FALSE(dropFiles(f.src, f.s, {broken.string()}));
  EXPECT_EQ(f.s.models[0], good);
  EXPECT_NE(f.s.reload_error.find("broken.dae"), std::string::npos) << f.s.reload_error;
  EXPECT_EQ(f.src.models, std::vector<std::string>{f.model.string()});
}

TEST(ViewReload, WarningsAreGroupedWithTheirCounts) {
  const auto g = groupWarnings({"a", "b", "a", "c", "a", "b"});
  ASSERT_EQ(g.size(), 3u);
  EXPECT_EQ(g[0], (std::pair<std::string, int>{"a", 3}));
  EXPECT_EQ(g[1], (std::pair<std::string, int>{"b", 2}));
  EXPECT_EQ(g[2], (std::pair<std::string, int>{"c", 1}));
}

constexpr const char* kGraph = R"({"version": 1,
  "parameters": [{"name": "speed", "min": 0, "max": 4}],
  "states": [{"name": "still", "clip": "idle"}, {"name": "moving", "clip": "walk"}],
  "transitions": [{"from": "still", "to": "moving", "conditions": [{"parameter": "speed", "op": ">", "value": 1}]}]})";

TEST(ViewReload, WatchedGraphIsReloadedAloneAndABadEditKeepsTheLastGoodGraph) {
  test::TempDir dir;
  const fs::path graph = dir / "graph.json";
  std::ofstream(graph) << kGraph;
  ViewSource src;
  ViewState s;
  src.models = {(kAssets / "character.dae").string()};
  src.anim.graph = graph.string();
  src.anim.params = {"speed=2"};
  ASSERT_TRUE(loadView(src, s, false).ok());
  auto* inst = s.world.try_get<AnimGraphInstance>(s.characters.front().root);
  ASSERT_NE(inst, nullptr);
  const auto model = s.models[0];
  const auto first = inst->graph;
  EXPECT_FLOAT_EQ(parameter(*inst, "speed"), 2.0f);
  // A good edit: a new graph on the same characters (the model is not re-imported).
  std::string edited = kGraph;
  edited.replace(edited.find("\"max\": 4"), 8, "\"max\": 5");
  rewrite(graph, edited);
  ASSERT_TRUE(reloadIfChanged(src, s));
  EXPECT_EQ(s.models[0], model);
  inst = s.world.try_get<AnimGraphInstance>(s.characters.front().root);
  EXPECT_NE(inst->graph, first);
  EXPECT_FLOAT_EQ(inst->graph->parameters[0].max, 5.0f);
  EXPECT_FLOAT_EQ(parameter(*inst, "speed"), 2.0f) << "parameters are kept by name";
  // A bad edit: one message naming the file and the JSON pointer; the last good graph stays.
  const auto good = inst->graph;
  edited.replace(edited.find("\"clip\": \"walk\""), 14, "\"clip\": \"wlk\"");
  rewrite(graph, edited);
  reloadIfChanged(src, s);
  EXPECT_EQ(s.world.get<AnimGraphInstance>(s.characters.front().root).graph, good);
  EXPECT_NE(s.reload_error.find("graph.json"), std::string::npos) << s.reload_error;
  EXPECT_NE(s.reload_error.find("/states/1/clip"), std::string::npos) << s.reload_error;
}

TEST(ViewReload, LookAtCameraTurnsTheHeadTowardsTheEye) {
  ViewSource src;
  ViewState s;
  src.models = {(kAssets / "character.dae").string()};
  src.anim.look_at = {"head=camera"};
  ASSERT_TRUE(loadView(src, s, false).ok());
  EXPECT_TRUE(s.look_at_camera);
  const Entity root = s.characters.front().root;
  const auto head = static_cast<std::size_t>(s.models[0]->skeleton->find("head"));
  const vec3 forward = s.world.get<IkGoals>(root).aims.at(0).forward;  // head-local: the model's +Z at rest
  const auto facing = [&](const vec3& eye) {
    aimAt(s.world, eye);
    updateScene(s.world, 0.0f);
    const mat4 m = s.world.get<Transform>(root).world * s.world.get<Skeleton>(root).model[head];
    return glm::dot(glm::normalize(mat3(m) * forward), glm::normalize(eye - vec3(m[3])));
  };
  EXPECT_GT(facing(vec3(3.0f, 1.6f, 1.0f)), 0.95f);
  EXPECT_GT(facing(vec3(-3.0f, 1.6f, 1.0f)), 0.95f);  // and follows the camera to the other side
}

}  // namespace
}  // namespace ossa::app
