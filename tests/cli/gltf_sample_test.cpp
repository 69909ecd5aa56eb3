// The sample character as glTF (assets/character.gltf + .bin, written from
// character.dae by tools/ossa_to_gltf): posed at the same times, the glTF and
// the COLLADA versions agree within 1e-6 m, on the CPU (`ossa pose`) and on the
// GPU (`ossa pose --gpu`, the real skinned.vert).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "ossa/gpu/gpu.hpp"
#include "support/process.hpp"

namespace ossa::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kDae = std::string(OSSA_SOURCE_DIR) + "/assets/character.dae";
const std::string kGltf = std::string(OSSA_SOURCE_DIR) + "/assets/character.gltf";

fs::path scratch(const std::string& name) {
  const char* env = std::getenv("OSSA_TEST_OUT");
  fs::path p = fs::path(env && *env ? env : "test_out") / "gltf_sample" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

json pose(const std::string& model, const std::string& clip, const std::string& time, bool gpu, const fs::path& out) {
  std::vector<std::string> args{OSSA_EXE, "pose", model, "--clip", clip, "--time", time, "--out", out.string()};
  if (gpu) args.push_back("--gpu");
  const ProcessResult r = run(args, 300);
  EXPECT_TRUE(r.exited && r.status == 0) << model << " at " << time << ": " << r.err;
  if (!r.exited || r.status != 0) return json();
  return json::parse(slurp(out));
}

using Vec = std::array<double, 3>;

std::vector<Vec> points(const json& a) {
  std::vector<Vec> v;
  for (const auto& p : a) v.push_back({p[0].get<double>(), p[1].get<double>(), p[2].get<double>()});
  return v;
}

/// Vertex order by rest position: the two importers may order vertices
/// differently; vertices at one rest position share their weights (the sample
/// weights positions), so they pose alike and ties need no further key.
std::vector<std::size_t> byRest(const std::vector<Vec>& rest) {
  std::vector<std::size_t> order(rest.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return rest[a] < rest[b]; });
  return order;
}

struct Diff {
  double worst = 0;  ///< largest coordinate difference between the two poses
  double moved = 0;  ///< largest coordinate difference between a pose and its rest
};

/// Two meshes' poses: positions and rests compared in rest-position order.
Diff diffMesh(const json& ma, const json& mb) {
  Diff d;
  const auto ra = points(ma["rest"]), rb = points(mb["rest"]);
  const auto pa = points(ma["positions"]), pb = points(mb["positions"]);
  if (pa.size() != pb.size() || ra.size() != pa.size() || rb.size() != pb.size()) return {1e30, 0};
  const auto oa = byRest(ra), ob = byRest(rb);
  for (std::size_t i = 0; i < pa.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      d.worst = std::max(d.worst, std::abs(ra[oa[i]][k] - rb[ob[i]][k]));
      d.worst = std::max(d.worst, std::abs(pa[oa[i]][k] - pb[ob[i]][k]));
      d.moved = std::max(d.moved, std::abs(pa[oa[i]][k] - ra[oa[i]][k]));
    }
  return d;
}

/// The poses of two files, mesh for mesh. The importers may list meshes in
/// another order (glTF: the order of the nodes that carry them), so each mesh
/// of `a` is compared with the closest mesh of `b` of its size (names differ too:
/// several COLLADA meshes on one node become primitives of one glTF mesh).
Diff compare(const json& a, const json& b) {
  Diff d;
  EXPECT_EQ(a["meshes"].size(), b["meshes"].size());
  for (const auto& ma : a["meshes"]) {
    Diff best{1e30, 0};
    for (const auto& mb : b["meshes"]) {
      const Diff m = diffMesh(ma, mb);
      if (m.worst < best.worst) best = m;
    }
    EXPECT_LT(best.worst, 1e30) << "no mesh like '" << ma["name"] << "' of " << ma["positions"].size() << " vertices in the other file";
    d.worst = std::max(d.worst, best.worst);
    d.moved = std::max(d.moved, best.moved);
  }
  return d;
}

/// Node name -> its parent's name ("" for a root): the hierarchy, whatever the order.
std::map<std::string, std::string> parentsByName(const json& skeleton) {
  std::map<std::string, std::string> m;
  const auto& names = skeleton["names"];
  const auto& parents = skeleton["parents"];
  for (std::size_t i = 0; i < names.size() && i < parents.size(); ++i) {
    const int p = parents[i].get<int>();
    m[names[i].get<std::string>()] = p < 0 ? "" : names[static_cast<std::size_t>(p)].get<std::string>();
  }
  EXPECT_EQ(m.size(), names.size()) << "node names are unique";
  return m;
}

struct Moment {
  const char* clip;
  const char* time;
};
const Moment kMoments[] = {{"idle", "0.3"}, {"idle", "1.7"}, {"walk", "0.25"}, {"walk", "0.8"}, {"wave", "0.5"}, {"wave", "1.45"}};

TEST(GltfSample, FilesExistAndImport) {
  ASSERT_TRUE(fs::exists(kGltf)) << "regenerate with build/tools/ossa_to_gltf assets/character.dae assets/character.gltf";
  ASSERT_TRUE(fs::exists(fs::path(kGltf).replace_extension(".bin")));
  const ProcessResult a = run({OSSA_EXE, "inspect", "--json", kDae}), b = run({OSSA_EXE, "inspect", "--json", kGltf});
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const json ja = json::parse(a.out), jb = json::parse(b.out);
  EXPECT_EQ(jb["format"], "gltf");
  EXPECT_EQ(parentsByName(jb["skeleton"]), parentsByName(ja["skeleton"])) << "same nodes, same parents (any order)";
  EXPECT_EQ(jb["skeleton"]["joints"], ja["skeleton"]["joints"]);
  ASSERT_EQ(jb["clips"].size(), ja["clips"].size());
  for (std::size_t c = 0; c < ja["clips"].size(); ++c) {
    EXPECT_EQ(jb["clips"][c]["name"], ja["clips"][c]["name"]);
    EXPECT_NEAR(jb["clips"][c]["start"].get<double>(), ja["clips"][c]["start"].get<double>(), 1e-6);
    EXPECT_NEAR(jb["clips"][c]["end"].get<double>(), ja["clips"][c]["end"].get<double>(), 1e-6);
    EXPECT_EQ(jb["clips"][c]["channels"], ja["clips"][c]["channels"]);
  }
  ASSERT_EQ(jb["meshes"].size(), 1u);
  EXPECT_EQ(jb["meshes"][0]["vertices"], ja["meshes"][0]["vertices"]);
  EXPECT_EQ(jb["meshes"][0]["triangles"], ja["meshes"][0]["triangles"]);
  EXPECT_EQ(jb["meshes"][0]["joints"], ja["meshes"][0]["joints"]);
  EXPECT_EQ(jb["meshes"][0]["max_influences"], ja["meshes"][0]["max_influences"]);
  ASSERT_EQ(jb["materials"].size(), 1u);
  EXPECT_EQ(jb["materials"][0]["name"], ja["materials"][0]["name"]);
  ASSERT_EQ(jb["images"].size(), 1u);
  EXPECT_TRUE(jb["images"][0]["found"].get<bool>()) << "character.png is decoded";
  EXPECT_EQ(jb["images"][0]["width"], 256);
  EXPECT_EQ(jb["warnings"].size(), 0u) << jb["warnings"].dump(1);
}

TEST(GltfSample, PosesAgreeWithColladaOnTheCpu) {
  const fs::path dir = scratch("cpu");
  for (const Moment& m : kMoments) {
    SCOPED_TRACE(std::string(m.clip) + " at " + m.time);
    const json a = pose(kDae, m.clip, m.time, false, dir / "dae.json");
    const json b = pose(kGltf, m.clip, m.time, false, dir / "gltf.json");
    ASSERT_FALSE(a.is_null() || b.is_null());
    EXPECT_EQ(b["clip"], m.clip);
    const Diff d = compare(a, b);
    EXPECT_LE(d.worst, 1e-6) << "metres";
    EXPECT_GT(d.moved, 0.01) << "the pose equals the rest pose";
  }
}

TEST(GltfSample, PosesAgreeWithColladaOnTheGpu) {
  if (!gpu::Gpu::available()) GTEST_SKIP() << "no Vulkan device on this machine";
  const fs::path dir = scratch("gpu");
  for (const Moment& m : {kMoments[1], kMoments[3], kMoments[4]}) {
    SCOPED_TRACE(std::string(m.clip) + " at " + m.time);
    const json a = pose(kDae, m.clip, m.time, true, dir / "dae.json");
    const json b = pose(kGltf, m.clip, m.time, true, dir / "gltf.json");
    ASSERT_FALSE(a.is_null() || b.is_null());
    EXPECT_EQ(a["skinning"], "gpu");
    EXPECT_EQ(b["skinning"], "gpu");
    const Diff d = compare(a, b);
    EXPECT_LE(d.worst, 1e-6) << "metres";
    EXPECT_GT(d.moved, 0.01) << "the pose equals the rest pose";
  }
}

}  // namespace
}  // namespace ossa::test

namespace ossa::test {
namespace {

// ossa_to_gltf round trip: COLLADA files with morphs (animated weights), several
// clips, several meshes and a twisted arm, written as .glb, pose like the
// original at the start, middle and end of their first clip (CPU). This checks
// the glTF writer (tools/gltf_writer.cpp) as much as the importer.
TEST(GltfWriter, ConvertedFilesPoseLikeTheirCollada) {
  const fs::path src = OSSA_SOURCE_DIR;
  const fs::path dir = scratch("roundtrip");
  for (const fs::path& dae : {src / "tests/fuzz/seeds/morph_skin_animated.dae", src / "tests/fuzz/seeds/anim_idref_clips.dae",
                              src / "tests/fuzz/seeds/primitives.dae", src / "tests/data/twisted_arm.dae", src / "tests/hostile/valid.dae"}) {
    SCOPED_TRACE(dae.string());
    const fs::path glb = dir / (dae.stem().string() + ".glb");
    const ProcessResult conv = run({OSSA_TO_GLTF, dae.string(), glb.string()});
    ASSERT_EQ(conv.status, 0) << conv.err;
    EXPECT_EQ(conv.err.find("warning"), std::string::npos) << conv.err;
    for (const char* time : {"0", "0.5", "0.9"}) {
      SCOPED_TRACE(std::string("t = ") + time);
      const ProcessResult a = run({OSSA_EXE, "pose", dae.string(), "--time", time});
      const ProcessResult b = run({OSSA_EXE, "pose", glb.string(), "--time", time});
      ASSERT_EQ(a.status, 0) << a.err;
      ASSERT_EQ(b.status, 0) << b.err;
      const json ja = json::parse(a.out), jb = json::parse(b.out);
      EXPECT_EQ(ja["clip"], jb["clip"]);
      EXPECT_LE(compare(ja, jb).worst, 1e-5) << "metres";
    }
  }
}

}  // namespace
}  // namespace ossa::test
