// The `ossa` program as a user runs it: help, errors, inspect, render, pose.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <nlohmann/json.hpp>

#include "ossa/assets/image_io.hpp"
#include "ossa/gpu/gpu.hpp"
#include "support/cli_run.hpp"
#include "support/process.hpp"

namespace ossa {
namespace {

namespace fs = std::filesystem;
using test::run;

using test::expectOneErrorLine;
using test::kExe;
using test::kSample;
using test::scratch;

TEST(Cli, HelpListsEveryCommand) {
  auto r = run({kExe, "--help"});
  EXPECT_EQ(r.status, 0);
  for (const char* sub : {"view", "render", "inspect", "pose"}) EXPECT_NE(r.out.find(sub), std::string::npos) << sub;
  auto rr = run({kExe, "render", "--help"});
  EXPECT_EQ(rr.status, 0);
  for (const char* opt : {"--out", "--frames", "--fps", "--size", "--clip", "--time", "--instances", "--camera"})
    EXPECT_NE(rr.out.find(opt), std::string::npos) << opt;
  auto rp = run({kExe, "pose", "--help"});
  EXPECT_NE(rp.out.find("--gpu"), std::string::npos);
}

TEST(Cli, VersionPrintsTheVersion) {
  auto r = run({kExe, "--version"});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("ossa 0."), std::string::npos) << r.out;
  // ...and the image codec module it found in the build tree.
  EXPECT_NE(r.out.find("image codec: OpenImageIO "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ossa_image_oiio.so)"), std::string::npos) << r.out;
}

TEST(Cli, MissingFileIsOneErrorLine) {
  expectOneErrorLine(run({kExe, "inspect", "/nonexistent/model.dae"}), "/nonexistent/model.dae");
  expectOneErrorLine(run({kExe, "render", "/nonexistent/model.dae", "--out", "/tmp/x"}), "/nonexistent/model.dae");
}

TEST(Cli, BadFlagIsOneErrorLine) {
  expectOneErrorLine(run({kExe, "inspect", kSample, "--bogus"}), "--bogus");
  expectOneErrorLine(run({kExe, "render", kSample, "--out", "/tmp/x", "--frames", "-3"}), "--frames");
  expectOneErrorLine(run({kExe, "render", kSample, "--out", "/tmp/x", "--size", "12by3"}), "--size");
  expectOneErrorLine(run({kExe}), "subcommand");
}

TEST(Cli, BrokenModelNamesFileAndLine) {
  auto dir = scratch("broken");
  const auto f = dir / "broken.dae";
  std::ofstream(f) << "<?xml version=\"1.0\"?>\n<COLLADA version=\"1.4.1\">\n  <asset>\n  </assetx>\n</COLLADA>\n";
  auto r = run({kExe, "inspect", f.string()});
  expectOneErrorLine(r, f.string() + ":4");
}

TEST(Cli, UnknownClipIsAnError) {
  auto dir = scratch("unknown_clip");
  expectOneErrorLine(run({kExe, "render", kSample, "--out", dir.string(), "--clip", "dance"}), "dance");
  EXPECT_TRUE(fs::is_empty(dir)) << "a failed render left files behind";
}

TEST(Cli, InspectJsonFollowsTheSchema) {
  auto r = run({kExe, "inspect", kSample, "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "collada");
  EXPECT_EQ(j["up_axis"], "Y_UP");
  EXPECT_DOUBLE_EQ(j["unit_meter"].get<double>(), 1.0);
  ASSERT_EQ(j["meshes"].size(), 1u);
  const auto& m = j["meshes"][0];
  for (const char* k : {"name", "vertices", "triangles", "source_positions", "material", "skinned", "max_influences"})
    EXPECT_TRUE(m.contains(k)) << k;
  EXPECT_GT(m["vertices"].get<int>(), 1000);
  EXPECT_EQ(m["triangles"].get<int>(), 5568);
  EXPECT_EQ(m["source_positions"].get<int>(), 2812);
  EXPECT_TRUE(m["skinned"].get<bool>());
  EXPECT_EQ(m["max_influences"].get<int>(), 4);
  EXPECT_EQ(j["skeleton"]["joints"].get<int>(), 14);
  EXPECT_EQ(j["skeleton"]["names"].size(), j["skeleton"]["parents"].size());
  std::vector<std::string> clips;
  for (const auto& c : j["clips"]) clips.push_back(c["name"]);
  EXPECT_EQ(clips, (std::vector<std::string>{"idle", "walk", "wave"}));
  ASSERT_EQ(j["images"].size(), 1u);
  EXPECT_TRUE(j["images"][0]["found"].get<bool>());
  EXPECT_TRUE(j["materials"][0]["base_color"].is_array());
  // The sample is a textured lambert whose texture has no transparent texels.
  const auto& mat = j["materials"][0];
  EXPECT_EQ(mat["model"], "lambert");
  EXPECT_EQ(mat["alpha_mode"], "opaque");
  EXPECT_DOUBLE_EQ(mat["opacity"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(mat["alpha_cutoff"].get<double>(), 0.5);
  EXPECT_EQ(mat["specular"], nlohmann::json({0.0, 0.0, 0.0}));
  EXPECT_EQ(mat["emission"], nlohmann::json({0.0, 0.0, 0.0}));
  EXPECT_TRUE(mat["shininess"].is_number());
  EXPECT_DOUBLE_EQ(mat["roughness"].get<double>(), 1.0);  // lambert: a rough dielectric
  const auto& base = mat["textures"]["base_color"];
  ASSERT_TRUE(base.is_object()) << mat.dump();
  EXPECT_EQ(base["image"], j["images"][0]["name"]);
  EXPECT_EQ(base["tex_coord"], 0);
  EXPECT_EQ(base["scale"], nlohmann::json({1.0, 1.0}));
  EXPECT_EQ(mat["textures"]["normal"], nullptr);
  EXPECT_TRUE(j["warnings"].is_array());
}

/// The sample with its effect replaced by a blended phong and a second, constant material.
fs::path materialFixture() {
  auto dir = scratch("materials");
  std::ifstream in(kSample);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "<lambert>";
  const std::size_t b = text.find(from), e = text.find("</lambert>");
  EXPECT_TRUE(b != std::string::npos && e != std::string::npos);
  text.replace(b, e + 10 - b,
               "<phong><emission><color>0.1 0.2 0.3 1</color></emission><diffuse><color>0.5 0.5 0.5 1</color></diffuse>"
               "<specular><color>0.9 0.8 0.7 1</color></specular><shininess><float>10</float></shininess>"
               "<transparent opaque=\"RGB_ZERO\"><color>0.5 0.5 0.5 1</color></transparent>"
               "<transparency><float>1</float></transparency></phong>");
  const std::size_t lib = text.find("</library_effects>");
  text.insert(lib, "<effect id=\"glow\"><profile_COMMON><technique sid=\"t\"><constant><emission><color>1 0.5 0 1</color>"
                   "</emission></constant></technique></profile_COMMON></effect>");
  const std::size_t mats = text.find("</library_materials>");
  text.insert(mats, "<material id=\"glow-material\" name=\"glow\"><instance_effect url=\"#glow\"/></material>");
  const fs::path f = dir / "materials.dae";
  std::ofstream(f) << text;
  return f;
}

TEST(Cli, InspectJsonShowsEachMaterialsModelAndParameters) {
  const fs::path f = materialFixture();
  auto r = run({kExe, "inspect", f.string(), "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["materials"].size(), 2u) << r.out;
  const auto& phong = j["materials"][0];
  EXPECT_EQ(phong["name"], "character");
  EXPECT_EQ(phong["model"], "phong");
  EXPECT_NEAR(phong["specular"][0].get<double>(), 0.9, 1e-6);
  EXPECT_NEAR(phong["specular"][2].get<double>(), 0.7, 1e-6);
  EXPECT_DOUBLE_EQ(phong["shininess"].get<double>(), 40.0);  // phong 10 as Blinn-Phong
  EXPECT_NEAR(phong["emission"][1].get<double>(), 0.2, 1e-6);
  EXPECT_NEAR(phong["opacity"].get<double>(), 0.5, 1e-6);  // RGB_ZERO grey: 1 - 0.5
  EXPECT_EQ(phong["alpha_mode"], "blend");
  const auto& glow = j["materials"][1];
  EXPECT_EQ(glow["model"], "constant");
  EXPECT_EQ(glow["alpha_mode"], "opaque");
  EXPECT_NEAR(glow["base_color"][1].get<double>(), 0.5, 1e-6);
  EXPECT_EQ(glow["texture"], nullptr);
  // The metallic-roughness conversion (docs/collada.md): exponent 40, specular x 0.08.
  EXPECT_DOUBLE_EQ(phong["metallic"].get<double>(), 0.0);
  EXPECT_NEAR(phong["roughness"].get<double>(), std::sqrt(std::sqrt(2.0 / 42.0)), 1e-6);
  EXPECT_NEAR(phong["f0"][0].get<double>(), 0.072, 1e-6);
  EXPECT_NEAR(phong["f0"][2].get<double>(), 0.056, 1e-6);
  EXPECT_EQ(phong["textures"]["base_color"], nullptr);
  EXPECT_DOUBLE_EQ(glow["roughness"].get<double>(), 1.0);
  EXPECT_NEAR(glow["f0"][1].get<double>(), 0.04, 1e-6);

  auto h = run({kExe, "inspect", f.string()});
  ASSERT_EQ(h.status, 0) << h.err;
  EXPECT_NE(h.out.find("phong"), std::string::npos) << h.out;
  EXPECT_NE(h.out.find("specular (0.90 0.80 0.70) shininess 40"), std::string::npos) << h.out;
  EXPECT_NE(h.out.find("opacity 0.50  blend"), std::string::npos) << h.out;
  EXPECT_NE(h.out.find("metallic 0.00  roughness 0.47  f0 (0.072 0.064 0.056)"), std::string::npos) << h.out;
  EXPECT_NE(h.out.find("constant"), std::string::npos) << h.out;
}

// The look flags: the defaults draw the ground (and its shadow), --ground off
// --shadows off --msaa 1 does not; bad values are one error line and exit 1.
TEST(Cli, RenderLookFlags) {
  for (const char* bad : {"--msaa=3", "--shadows=maybe", "--ground=yes"}) {
    auto dir = scratch("look_bad");
    auto r = run({kExe, "render", kSample, "--out", dir.string(), bad});
    EXPECT_EQ(r.status, 1) << bad;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("ossa: error: --"), std::string::npos) << r.err;
  }
  if (!gpu::Gpu::available()) GTEST_SKIP() << "no Vulkan device on this machine";
  auto on = scratch("look_on"), off = scratch("look_off");
  auto a = run({kExe, "render", kSample, "--out", on.string(), "--time", "0.3", "--size", "96x96", "--validate"});
  ASSERT_EQ(a.status, 0) << a.err;
  auto b = run({kExe, "render", kSample, "--out", off.string(), "--time", "0.3", "--size", "96x96", "--ground", "off",
                "--shadows", "off", "--msaa", "1", "--validate"});
  ASSERT_EQ(b.status, 0) << b.err;
  auto with = loadImage(on / "frame_0000.png"), without = loadImage(off / "frame_0000.png");
  ASSERT_TRUE(with && without);
  // The bottom row: the ground by default, the clear colour without it.
  auto grey = [](const ImageData& img) {
    int n = 0;
    for (int x = 0; x < img.width; ++x) n += img.rgba[(std::size_t(img.height - 1) * img.width + x) * 4 + 1] > 60;
    return n;
  };
  EXPECT_GT(grey(*with), 48) << "no ground under the character by default";
  EXPECT_EQ(grey(*without), 0) << "--ground off still drew a ground";
}

TEST(Cli, RenderWritesNonBlankFramesThatMove) {
  if (!gpu::Gpu::available()) GTEST_SKIP() << "no Vulkan device on this machine";
  auto dir = scratch("render");
  auto r = run({kExe, "render", kSample, "--out", dir.string(), "--frames", "4", "--fps", "6", "--size", "160x200",
                "--clip", "walk", "--validate"});
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<ImageData> frames;
  for (int i = 0; i < 4; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.png", i);
    auto img = loadImage(dir / name);
    ASSERT_TRUE(img) << img.error().str();
    EXPECT_EQ(img->width, 160);
    EXPECT_EQ(img->height, 200);
    frames.push_back(std::move(*img));
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 4) << "stray files in the output";
  const std::uint8_t* bg = frames[0].rgba.data();  // corner pixel: the clear colour
  for (std::size_t f = 0; f < frames.size(); ++f) {
    std::size_t fg = 0, moved = 0;
    for (std::size_t i = 0; i < frames[f].rgba.size(); i += 4) {
      fg += std::abs(int(frames[f].rgba[i]) - int(bg[0])) + std::abs(int(frames[f].rgba[i + 2]) - int(bg[2])) > 20;
      if (f > 0) moved += frames[f].rgba[i] != frames[f - 1].rgba[i];
    }
    EXPECT_GT(fg, 1000u) << "frame " << f << " is (nearly) blank";
    if (f > 0) {
      EXPECT_GT(moved, 100u) << "frame " << f << " equals the one before";
    }
  }
}

TEST(Cli, PoseOnCpuAndGpuAgree) {
  if (!gpu::Gpu::available()) GTEST_SKIP() << "no Vulkan device on this machine";
  auto dir = scratch("pose");
  for (const char* t : {"0.25", "0.8"}) {
    auto cpu = run({kExe, "pose", kSample, "--time", t, "--clip", "walk", "--out", (dir / "cpu.json").string()});
    auto gpu = run({kExe, "pose", kSample, "--time", t, "--clip", "walk", "--gpu", "--out", (dir / "gpu.json").string()});
    ASSERT_EQ(cpu.status, 0) << cpu.err;
    ASSERT_EQ(gpu.status, 0) << gpu.err;
    auto a = nlohmann::json::parse(test::slurp(dir / "cpu.json"));
    auto b = nlohmann::json::parse(test::slurp(dir / "gpu.json"));
    EXPECT_EQ(a["skinning"], "cpu");
    EXPECT_EQ(b["skinning"], "gpu");
    EXPECT_EQ(a["space"], "engine");
    EXPECT_EQ(a["clip"], "walk");
    ASSERT_EQ(a["meshes"].size(), 1u);
    const auto& pa = a["meshes"][0]["positions"];
    const auto& pb = b["meshes"][0]["positions"];
    const auto& rest = a["meshes"][0]["rest"];
    ASSERT_EQ(pa.size(), pb.size());
    ASSERT_EQ(pa.size(), a["meshes"][0]["source_index"].size());
    double worst = 0, moved = 0;
    for (std::size_t i = 0; i < pa.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        worst = std::max(worst, std::abs(pa[i][k].get<double>() - pb[i][k].get<double>()));
        moved = std::max(moved, std::abs(pa[i][k].get<double>() - rest[i][k].get<double>()));
      }
    EXPECT_LE(worst, 1e-5 * 1.8) << "CPU and GPU disagree at t=" << t;
    EXPECT_GT(moved, 0.01) << "the pose equals the rest pose";
  }
}

TEST(Cli, PoseDualQuaternionKeepsTheTwistedArmsJointOnCpuAndGpu) {
  // tests/data/twisted_arm.dae at t = 1: the forearm twisted 180 degrees. Ring 16
  // of 33 (24 vertices) sits at the joint, weighted 50/50 between the two joints.
  const std::string arm = std::string(OSSA_SOURCE_DIR) + "/tests/data/twisted_arm.dae";
  auto dir = scratch("pose_dq");
  auto pose = [&](const std::string& name, std::vector<std::string> extra) {
    std::vector<std::string> args{kExe, "pose", arm, "--time", "1", "--out", (dir / name).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    auto r = run(args);
    EXPECT_EQ(r.status, 0) << r.err;
    return nlohmann::json::parse(test::slurp(dir / name));
  };
  // The radius of the ring at the joint, smallest over its vertices.
  auto jointRadius = [](const nlohmann::json& j) {
    double r = 1e9;
    const auto& p = j["meshes"][0]["positions"];
    for (int i = 16 * 24; i < 17 * 24; ++i) r = std::min(r, std::hypot(p[i][0].get<double>(), p[i][2].get<double>()));
    return r;
  };
  const auto linear = pose("linear.json", {});
  const auto dq = pose("dq.json", {"--skinning", "dual-quaternion"});
  EXPECT_EQ(linear["method"], "linear");
  EXPECT_EQ(dq["method"], "dual-quaternion");
  EXPECT_LT(jointRadius(linear), 1e-3) << "linear blending collapses the joint (the candy wrapper)";
  EXPECT_GT(jointRadius(dq), 0.085) << "dual quaternions keep the 0.09 x 0.16 ellipse";
  if (gpu::Gpu::available()) {
    const auto gpu = pose("dq_gpu.json", {"--skinning", "dual-quaternion", "--gpu"});
    const auto& a = dq["meshes"][0]["positions"];
    const auto& b = gpu["meshes"][0]["positions"];
    ASSERT_EQ(a.size(), b.size());
    double worst = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(a[i][k].get<double>() - b[i][k].get<double>()));
    EXPECT_LE(worst, 1e-5 * 2.0) << "CPU and GPU dual quaternions disagree";
  }
  expectOneErrorLine(run({kExe, "pose", arm, "--time", "1", "--skinning", "dual_quaternion"}), "--skinning");
}

const std::string kMorphed = std::string(OSSA_SOURCE_DIR) + "/tests/fuzz/seeds/morph_nested.dae";

// Morphs: pose applies them (defaults, then --morph), `rest` stays the base mesh.
TEST(Cli, PoseAppliesMorphsAndKeepsTheBaseAsRest) {
  auto dir = scratch("pose_morph");
  auto r = run({kExe, "pose", kMorphed, "--time", "0", "--morph", "up=2", "--morph", "far=0", "--out", (dir / "p.json").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(test::slurp(dir / "p.json"));
  const auto& m = j["meshes"][0];
  for (std::size_t v = 0; v < m["positions"].size(); ++v) {
    const int s = m["source_index"][v];
    const double y = m["positions"][v][1], x = m["positions"][v][0];
    if (s == 2) { EXPECT_NEAR(y, 3.0, 1e-6); }            // up = 2: +2 in y
    if (s == 3) { EXPECT_NEAR(x, -0.25, 1e-6); }          // side at its default 0.25
    if (s == 2) { EXPECT_NEAR(double(m["rest"][v][1]), 1.0, 1e-6); }  // the base
  }
}

TEST(Cli, BadMorphFlagsAreOneErrorLine) {
  expectOneErrorLine(run({kExe, "pose", kMorphed, "--time", "0", "--morph", "nose=1"}), "no morph target named 'nose'");
  expectOneErrorLine(run({kExe, "pose", kMorphed, "--time", "0", "--morph", "up=nan"}), "is not a finite number");
  expectOneErrorLine(run({kExe, "pose", kMorphed, "--time", "0", "--morph", "up"}), "expected NAME=WEIGHT");
}

TEST(Cli, InspectListsMorphTargetsAndWeightTracks) {
  const std::string f = std::string(OSSA_SOURCE_DIR) + "/tests/fuzz/seeds/morph_skin_animated.dae";
  auto r = run({kExe, "inspect", f, "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  const auto& t = j["meshes"][0]["morph_targets"];
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0]["name"], "up");
  EXPECT_EQ(t[0]["vertices"], 1);
  ASSERT_EQ(j["morph_channels"].size(), 2u);
  EXPECT_EQ(j["morph_channels"][1]["default_weight"], 0.25);
  ASSERT_EQ(j["clips"][0]["weight_tracks"].size(), 2u);
  EXPECT_EQ(j["clips"][0]["weight_tracks"][1]["name"], "side");
  auto h = run({kExe, "inspect", f});
  ASSERT_EQ(h.status, 0) << h.err;
  EXPECT_NE(h.out.find("morph targets of base: 2"), std::string::npos) << h.out;
  EXPECT_NE(h.out.find("weight side"), std::string::npos) << h.out;
}

TEST(Cli, PoseRefusesADirectoryAsOutput) {
  auto dir = scratch("pose_dir");
  expectOneErrorLine(run({kExe, "pose", kSample, "--time", "0", "--out", dir.string()}), dir.string());
  EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
}  // namespace ossa

namespace ossa {
namespace {

// A lost device or a failed swapchain recreation is a clear error and a clean exit.
TEST(GpuFailureCli, DeviceLostDuringRenderIsOneErrorLine) {
  if (!gpu::Gpu::available()) GTEST_SKIP() << "no Vulkan device on this machine";
  auto dir = scratch("device_lost");
  auto r = run({"/usr/bin/env", "OSSA_INJECT_FAILURE=device_lost:2", kExe, "render", kSample, "--out", dir.string(),
                "--frames", "5", "--size", "64x64"});
  EXPECT_TRUE(r.exited) << "killed by signal " << r.status;
  EXPECT_EQ(r.status, 1);
  // Progress lines come first (stderr is not a terminal); the last line is the one error.
  auto lines = r.errLines();
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back().rfind("ossa: error: ", 0), 0u) << r.err;
  EXPECT_NE(lines.back().find("VK_ERROR_DEVICE_LOST"), std::string::npos) << r.err;
  EXPECT_EQ(std::count_if(lines.begin(), lines.end(), [](const std::string& l) { return l.rfind("ossa: error", 0) == 0; }), 1);
  // Frames 0 and 1 were submitted and written whole; nothing partial follows them.
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"frame_0000.png", "frame_0001.png"}));
}

TEST(GpuFailureCli, BadInjectionSpecIsOneErrorLine) {
  if (!gpu::Gpu::available()) GTEST_SKIP() << "no Vulkan device on this machine";
  auto dir = scratch("bad_injection");
  expectOneErrorLine(run({"/usr/bin/env", "OSSA_INJECT_FAILURE=meteor:1", kExe, "render", kSample, "--out",
                          dir.string(), "--frames", "1"}),
                     "failure injection");
}

TEST(GpuFailureCli, FailedSwapchainRecreationIsOneErrorLine) {
  if (!gpu::Gpu::available()) GTEST_SKIP() << "no Vulkan device on this machine";
  auto dir = scratch("swapchain");
  std::ofstream(dir / "script.txt") << "0.5 resize 500 400\n";
  // On its own X server, ready before the viewer starts (support/x-session.sh).
  auto r = run({OSSA_X_SESSION, "--", "/usr/bin/env", "OSSA_INJECT_FAILURE=swapchain:0", kExe, "view", kSample, "--size",
                "320x240", "--script", (dir / "script.txt").string(), "--exit-after", "4"});
  expectOneErrorLine(r, "VK_ERROR_SURFACE_LOST_KHR");
}

}  // namespace
}  // namespace ossa
