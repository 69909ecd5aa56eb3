// --retarget and inspect --retarget as a user runs them: Soldier_act.glb's Mixamo clips on
// the sample character and the sample's walk on Soldier_act, the map files' errors, and
// golden frames of both (tests/render/golden/retarget_*.png; OSSA_UPDATE_GOLDENS=1 rewrites them).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <nlohmann/json.hpp>

#include "support/golden.hpp"
#include "support/cli_run.hpp"
#include "support/process.hpp"

namespace ossa {
namespace {

namespace fs = std::filesystem;
using test::expectOneErrorLine, test::kExe, test::kSample, test::run, test::scratch;

const std::string kSampleMap = std::string(OSSA_SOURCE_DIR) + "/assets/character.retarget.json";
const std::string kSoldier = (fs::path(OSSA_SOURCE_DIR) / "../shared/humanoids/Soldier_act.glb").lexically_normal().string();

#define OSSA_REQUIRE_SOLDIER() \
  if (!fs::exists(kSoldier)) GTEST_SKIP() << kSoldier << " is missing (../shared/humanoids)"

nlohmann::json inspectMap(const std::string& model, const std::string& other) {
  auto r = run({kExe, "inspect", model, "--retarget", other, "--json"});
  EXPECT_EQ(r.status, 0) << r.err;
  return nlohmann::json::parse(r.out, nullptr, false);
}

std::vector<std::string> strings(const nlohmann::json& a) { return a.get<std::vector<std::string>>(); }

TEST(CliRetarget, InspectPrintsTheMapAndTheUnmappedJoints) {
  OSSA_REQUIRE_SOLDIER();
  const auto j = inspectMap(kSample, kSoldier);  // Soldier's clips on the sample
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["target_names"], "file") << "assets/character.retarget.json beside the model";
  EXPECT_EQ(j["source_names"], "mixamo");
  EXPECT_EQ(j["root"], "root");
  EXPECT_EQ(j["pairs"].size(), 14u);
  EXPECT_EQ(strings(j["unmapped_target"]), (std::vector<std::string>{"Armature", "character"}));
  const auto unused = strings(j["unmapped_source"]);
  EXPECT_NE(std::find(unused.begin(), unused.end(), "mixamorig:LeftHandIndex1"), unused.end());
  bool arm = false;
  for (const auto& p : j["pairs"]) arm = arm || (p["target"] == "upperarm_L" && p["source"] == "mixamorig:LeftArm" && p["bone"] == "leftUpperArm");
  EXPECT_TRUE(arm) << j["pairs"].dump();

  const auto back = inspectMap(kSoldier, kSample);  // the sample's clips on Soldier
  EXPECT_EQ(back["target_names"], "mixamo");
  EXPECT_EQ(back["source_names"], "file");
  EXPECT_EQ(back["root"], "mixamorig:Hips");
  EXPECT_EQ(back["pairs"].size(), 14u);

  auto text = run({kExe, "inspect", kSample, "--retarget", kSoldier});
  EXPECT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("mapped: 14"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("unmapped target nodes (rest pose): 2"), std::string::npos) << text.out;
}

/// Writes `text` to DIR/name and returns the path.
std::string writeFile(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return (dir / name).string();
}

TEST(CliRetarget, MapFileErrorsAreOneLineWithTheFileAndTheJsonPointer) {
  const fs::path dir = scratch("retarget_errors");
  const auto pose = [&](const std::string& map) {  // the sample's clips on itself: no import warnings
    return run({kExe, "pose", kSample, "--time", "0.1", "--clips", kSample, "--retarget", map});
  };
  const struct {
    const char* name;
    const char* json;
    std::string error;  // after "FILE: "
  } cases[] = {
      {"syntax", R"({"humanoid": {"hips": "root",}})", "parse error at line 1, column 30"},
      {"bone", R"({"humanoid": {"hips": "root", "leftHnd": "x"}})", "/humanoid/leftHnd: 'leftHnd' is not a humanoid bone"},
      {"joint", R"({"humanoid": {"hips": "pelvis"}})", "/humanoid/hips: the target skeleton has no joint 'pelvis'"},
      {"pair", R"({"map": {"root": "mixamorig:Hipz"}})", "/map/root: the source skeleton has no joint 'mixamorig:Hipz'"},
      {"key", R"({"map": {}, "scale": 2})", "/scale: unknown key"},
      {"ref", R"({"map": {}, "reference": "apose"})", "/reference: must be \"tpose\" or \"bind\""},
      {"empty", R"({"humanoid": {}})", "/humanoid: names no bone"},
  };
  for (const auto& c : cases) {
    const std::string f = writeFile(dir, std::string(c.name) + ".json", c.json);
    expectOneErrorLine(pose(f), f + ": " + c.error);
  }
  expectOneErrorLine(pose((dir / "missing.json").string()), "--retarget");
}

/// Lowest and highest skinned y of `pose`'s JSON over every mesh.
std::pair<float, float> heightRange(const std::string& pose_json) {
  const auto j = nlohmann::json::parse(pose_json);
  float lo = 1e9f, hi = -1e9f;
  for (const auto& m : j["meshes"])
    for (const auto& p : m["positions"]) {
      lo = std::min(lo, p[1].get<float>());
      hi = std::max(hi, p[1].get<float>());
    }
  return {lo, hi};
}

TEST(CliRetarget, SoldiersRunKeepsTheSampleOnItsFeetAndTheMapFileEqualsAuto) {
  OSSA_REQUIRE_SOLDIER();
  auto off = run({kExe, "pose", kSample, "--time", "0.3", "--clips", kSoldier, "--clip", "run"});
  EXPECT_EQ(off.status, 1) << "by joint name no Mixamo track fits the sample";
  auto aut = run({kExe, "pose", kSample, "--time", "0.3", "--clips", kSoldier, "--retarget", "auto", "--clip", "run"});
  ASSERT_EQ(aut.status, 0) << aut.err;
  auto file = run({kExe, "pose", kSample, "--time", "0.3", "--clips", kSoldier, "--retarget", kSampleMap, "--clip", "run"});
  ASSERT_EQ(file.status, 0) << file.err;
  EXPECT_EQ(heightRange(aut.out), heightRange(file.out));
  auto rest = run({kExe, "pose", kSample, "--time", "0"});
  ASSERT_EQ(rest.status, 0) << rest.err;
  const auto [lo, hi] = heightRange(aut.out);
  const auto [rest_lo, rest_hi] = heightRange(rest.out);
  // A run: a foot near the ground (not sunk, not floating), the head about as high as standing.
  EXPECT_NEAR(lo, rest_lo, 0.12f) << "lowest point";
  EXPECT_GT(hi, rest_lo + 0.85f * (rest_hi - rest_lo)) << "highest point";
  EXPECT_LT(hi, rest_hi + 0.05f) << "highest point";
  // With the feet placed by IK where Soldier's went (scaled): still on its feet.
  auto ik = run({kExe, "pose", kSample, "--time", "0.3", "--clips", kSoldier, "--retarget", "auto", "--retarget-ik", "on",
                 "--clip", "run"});
  ASSERT_EQ(ik.status, 0) << ik.err;
  EXPECT_NEAR(heightRange(ik.out).first, rest_lo, 0.12f) << "lowest point with --retarget-ik on";
}

/// Renders `ossa render ARGS... --size 256x256 --out DIR` and compares its frame with the golden `name`.
void renderGolden(std::vector<std::string> args, const std::string& name) {
  const fs::path dir = scratch(name);
  args.insert(args.begin(), {kExe, "render"});
  args.insert(args.end(), {"--size", "256x256", "--out", dir.string()});
  auto r = run(args);
  ASSERT_EQ(r.status, 0) << r.err;
  auto img = loadImage(dir / "frame_0000.png");
  ASSERT_TRUE(img) << img.error().str();
  gpu::ImageRgba8 actual;
  actual.width = img->width;
  actual.height = img->height;
  actual.pixels = img->rgba;
  test::compareWithGolden(actual, name);
}

/// Renders MODEL --clips CLIPS --retarget auto --clip CLIP at `time` and compares it with the golden `name`.
void renderGolden(const std::string& model, const std::string& clips, const std::string& clip, double time,
                  const std::string& name) {
  renderGolden({model, "--clips", clips, "--retarget", "auto", "--clip", clip, "--time", std::to_string(time), "--camera",
                "30,10,4"},
               name);
}

TEST(CliRetarget, GoldenFramesOfTheRunOnTheSampleAndTheWalkOnSoldier) {
  OSSA_REQUIRE_SOLDIER();
  if (!gpu::Gpu::available()) GTEST_SKIP() << "no Vulkan device";
  renderGolden(kSample, kSoldier, "run", 0.2, "retarget_run_on_sample_t2");
  renderGolden(kSample, kSoldier, "run", 0.45, "retarget_run_on_sample_t4");
  renderGolden(kSoldier, kSample, "walk", 0.4, "retarget_walk_on_soldier_t4");
}

// A glTF character in the default look (PBR, the studio environment, shadows, ground, 4x MSAA):
// the Fox, textured, 1.3 s into its clip.
TEST(CliGolden, TheFoxInTheDefaultLook) {
  const std::string fox = std::string(OSSA_GLTF_CORPUS_DIR) + "/fox/Fox.glb";
  if (!fs::exists(fox)) GTEST_SKIP() << fox << " is not here";
  if (!gpu::Gpu::available()) GTEST_SKIP() << "no Vulkan device";
  renderGolden({fox, "--time", "1.3"}, "gltf_fox");
}

}  // namespace
}  // namespace ossa
