// `pose` with the Animation option group: the world matrices it prints, --ik and --look-at.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <nlohmann/json.hpp>

#include "ossa/assets/image_io.hpp"
#include "support/process.hpp"

namespace {

using ossa::test::run;
const std::string kExe = OSSA_EXE;
const std::string kSample = std::string(OSSA_SOURCE_DIR) + "/assets/character.dae";

struct Pose {
  nlohmann::json json;
  std::map<std::string, std::array<double, 3>> at;  ///< joint name -> world position
};

const std::string kWalkForward = std::string(OSSA_SOURCE_DIR) + "/tests/data/walk_forward.gltf";

/// `ossa pose MODEL EXTRA...`; the sample's idle at 0.5 s unless EXTRA names a time.
Pose pose(std::vector<std::string> extra, const std::string& model = kSample) {
  std::vector<std::string> args{kExe, "pose", model};
  if (std::find(extra.begin(), extra.end(), "--time") == extra.end()) args.insert(args.end(), {"--clip", "idle", "--time", "0.5"});
  args.insert(args.end(), extra.begin(), extra.end());
  auto r = run(args);
  EXPECT_EQ(r.status, 0) << r.err;
  Pose p;
  p.json = nlohmann::json::parse(r.out);
  for (const auto& j : p.json["joints"]) {
    const auto& w = j["world"];
    p.at[j["name"].get<std::string>()] = {w[12].get<double>(), w[13].get<double>(), w[14].get<double>()};
  }
  return p;
}

double dist(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

TEST(AnimCli, PosePrintsTheEntityAndEveryJointInWorldSpace) {
  const Pose p = pose({});
  ASSERT_EQ(p.json["transform"].size(), 16u);
  for (int k = 0; k < 16; ++k) EXPECT_EQ(p.json["transform"][k].get<double>(), (k % 5 == 0) ? 1.0 : 0.0);
  EXPECT_EQ(p.json["joints"].size(), 16u);  // 14 joints and 2 other nodes
  EXPECT_GT(p.at.at("head")[1], 1.4);       // the head is up, the feet are down
  EXPECT_LT(p.at.at("foot_L")[1], 0.2);
}

TEST(AnimCli, IkPutsTheFootOnTheTargetAndKeepsTheLegsBones) {
  const Pose base = pose({});
  const Pose ik = pose({"--ik", "foot_L=0.3,0.3,0.3,pole=0,0,1"});
  EXPECT_LT(dist(ik.at.at("foot_L"), {0.3, 0.3, 0.3}), 1e-5);
  EXPECT_NEAR(dist(ik.at.at("thigh_L"), ik.at.at("shin_L")), dist(base.at.at("thigh_L"), base.at.at("shin_L")), 1e-5);
  EXPECT_NEAR(dist(ik.at.at("shin_L"), ik.at.at("foot_L")), dist(base.at.at("shin_L"), base.at.at("foot_L")), 1e-5);
  EXPECT_EQ(ik.at.at("foot_R"), base.at.at("foot_R"));  // the other leg is untouched
  // The skinned vertices follow the new pose.
  EXPECT_NE(ik.json["meshes"][0]["positions"], base.json["meshes"][0]["positions"]);
  const Pose zero = pose({"--ik", "foot_L=0.3,0.3,0.3,weight=0"});
  EXPECT_EQ(zero.json["meshes"], base.json["meshes"]);
}

TEST(AnimCli, LookAtTurnsTheHead) {
  const Pose base = pose({});
  const Pose look = pose({"--look-at", "head=3,1.6,0"});
  // The head's forward (+Z column of its world matrix, as the rest pose faces) turns towards +X.
  const auto& hb = base.json["joints"][4]["world"];
  const auto& hl = look.json["joints"][4]["world"];
  ASSERT_EQ(base.json["joints"][4]["name"], "head");
  EXPECT_GT(hl[8].get<double>(), hb[8].get<double>() + 0.3);
}

TEST(AnimCli, RootMotionMovesTheEntityAndKeepsTheWorldPose) {
  // walk_forward.gltf: the hips move +Z 1.2 m per 1 s loop; pose steps 2.5 s at 1/60 s.
  const Pose moved = pose({"--clip", "walk", "--time", "2.5"}, kWalkForward);
  EXPECT_NEAR(moved.json["transform"][14].get<double>(), 3.0, 1e-4);
  EXPECT_NEAR(moved.at.at("hips")[2], 3.0, 1e-4);
  EXPECT_NEAR(moved.at.at("hips")[1], 1.03, 1e-4);  // the bob stays in the pose
  // Off: the clip plays as keyed, at document time, the entity stays at the origin.
  const Pose off = pose({"--clip", "walk", "--time", "0.5", "--root-motion", "off"}, kWalkForward);
  EXPECT_EQ(off.json["transform"][14].get<double>(), 0.0);
  EXPECT_NEAR(off.at.at("hips")[2], 0.6, 1e-6);
  // At 0.5 s both put the hips at the same world place.
  const Pose on = pose({"--clip", "walk", "--time", "0.5"}, kWalkForward);
  EXPECT_NEAR(on.at.at("hips")[2], 0.6, 1e-5);
  // A clip whose root stays is not moved: off by default, the output of --root-motion off.
  EXPECT_EQ(pose({"--clip", "idle", "--time", "2.5"}, kWalkForward).json,
            pose({"--clip", "idle", "--time", "2.5", "--root-motion", "off"}, kWalkForward).json);
  auto r = run({kExe, "pose", kWalkForward, "--clip", "walk", "--time", "-1"});
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.errLines().size(), 1u) << r.err;
}

TEST(AnimCli, LayersStackOnTheClip) {
  const Pose base = pose({});
  EXPECT_EQ(pose({"--layer", "wave,weight=0"}).json, base.json);
  const Pose masked = pose({"--layer", "wave,mask=chest"});
  for (const char* leg : {"thigh_L", "shin_L", "foot_L", "thigh_R", "foot_R", "root"})
    EXPECT_EQ(masked.at.at(leg), base.at.at(leg)) << leg;
  EXPECT_GT(dist(masked.at.at("lowerarm_R"), base.at.at("lowerarm_R")) + dist(masked.at.at("lowerarm_L"), base.at.at("lowerarm_L")), 0.05);
  const Pose additive = pose({"--layer", "wave,mode=additive,weight=0.5"});
  EXPECT_NE(additive.json["joints"], base.json["joints"]);
}


// render with root motion: the camera keeps the walking character in the picture (the figure
// stands 4.8 m away from its start by the last frame).
TEST(AnimCli, RenderFollowsACharacterThatRootMotionMoves) {
  const std::filesystem::path out = std::filesystem::path(OSSA_BINARY_DIR) / "tests/out/anim_cli_render";
  std::filesystem::remove_all(out);
  auto r = run({kExe, "render", kWalkForward, "--clip", "walk", "--frames", "9", "--fps", "2", "--size", "160x120",
                "--ground", "off", "--shadows", "off", "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto figure = [&](const char* name) {  // pixels brighter than the background
    auto img = ossa::loadImage(out / name);
    EXPECT_TRUE(img) << name;
    int n = 0;
    for (std::size_t i = 0; img && i + 3 < img->rgba.size(); i += 4) n += img->rgba[i] > 100 ? 1 : 0;
    return n;
  };
  const int first = figure("frame_0000.png"), last = figure("frame_0008.png");
  EXPECT_GT(first, 200);
  EXPECT_GT(last, first / 2) << "the character walked out of the picture";
}

TEST(AnimCli, BadIkAndLookAtSpecsAreOneErrorLine) {
  for (const std::vector<std::string>& bad : std::vector<std::vector<std::string>>{
           {"--ik", "nope=1,2,3"}, {"--ik", "foot_L=1,2"}, {"--ik", "foot_L=1,2,nan"}, {"--ik", "foot_L=1,2,3,pole=1"},
           {"--ik", "foot_L=1,2,3,weight=2"}, {"--ik", "foot_L=1,2,3,bend=1"}, {"--ik", "root=1,2,3"},
           {"--look-at", "head=camera"}, {"--look-at", "head"}, {"--look-at", "Armature=1,2,3"},
           {"--layer", "nope"}, {"--layer", "wave,weight=1.5"}, {"--layer", "wave,mask=nope"}, {"--layer", "wave,mode=blend"},
           {"--layer", "wave,speed=2"}, {"--foot-ik", "foot_L"}, {"--foot-ik", "a,b"}, {"--root-motion", "maybe"}}) {
    std::vector<std::string> args{kExe, "pose", kSample, "--time", "0.5"};
    args.insert(args.end(), bad.begin(), bad.end());
    auto r = run(args);
    EXPECT_EQ(r.status, 1) << bad[1];
    EXPECT_EQ(r.errLines().size(), 1u) << bad[1] << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << bad[1];
  }
}

TEST(AnimCli, TheSampleGraphBlendsBySpeedAndWavesByItsSlider) {
  const std::string graph = std::string(OSSA_SOURCE_DIR) + "/assets/character.graph.json";
  const std::string run_clip = std::string(OSSA_SOURCE_DIR) + "/assets/character_run.dae";
  const auto at = [&](std::vector<std::string> params) {
    std::vector<std::string> args{"--clips", run_clip, "--graph", graph, "--time", "1.5"};
    for (const std::string& p : params) args.insert(args.end(), {"--param", p});
    return pose(args);
  };
  const Pose idle = at({}), running = at({"speed=4"}), wave = at({"wave=1"});
  EXPECT_GT(dist(running.at.at("foot_L"), idle.at.at("foot_L")), 0.05);  // running moves the legs
  EXPECT_EQ(wave.at.at("foot_L"), idle.at.at("foot_L"));             // the wave is upper body only
  EXPECT_GT(dist(wave.at.at("lowerarm_R"), idle.at.at("lowerarm_R")) + dist(wave.at.at("lowerarm_L"), idle.at.at("lowerarm_L")), 0.05);
  for (const std::vector<std::string>& bad : std::vector<std::vector<std::string>>{
           {"--graph", graph, "--param", "sped=1"}, {"--graph", graph, "--param", "speed=x"}, {"--param", "speed=1"},
           {"--graph", std::string(OSSA_SOURCE_DIR) + "/README.md"}}) {
    std::vector<std::string> args{kExe, "pose", kSample, "--clips", run_clip, "--time", "1"};
    args.insert(args.end(), bad.begin(), bad.end());
    auto r = run(args);
    EXPECT_EQ(r.status, 1) << bad.back();
    EXPECT_EQ(r.errLines().size(), 1u) << r.err;
  }
}

}  // namespace
