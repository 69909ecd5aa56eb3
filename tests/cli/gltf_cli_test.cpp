// The ossa program with glTF files: inspect's JSON schema, errors, a glTF clip
// on a COLLADA character by joint name, a rendered Fox.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/process.hpp"

namespace ossa::test {
namespace {

using json = nlohmann::json;
const std::string kExe = OSSA_EXE;
const std::filesystem::path kFox = std::filesystem::path(OSSA_CORPUS_DIR).parent_path() / "corpus-gltf/fox/Fox.glb";
const std::string kCharacter = std::string(OSSA_SOURCE_DIR) + "/assets/character.dae";

std::filesystem::path outDir() {
  const char* o = std::getenv("OSSA_TEST_OUT");
  std::filesystem::path d = std::filesystem::path(o && *o ? o : "/tmp") / "gltf_cli";
  std::filesystem::create_directories(d);
  return d;
}

std::vector<std::string> keys(const json& j) {
  std::vector<std::string> k;
  for (auto it = j.begin(); it != j.end(); ++it) k.push_back(it.key());
  return k;
}

TEST(GltfCli, InspectJsonHasTheColladaSchema) {
  if (!std::filesystem::exists(kFox)) GTEST_SKIP() << "no corpus";
  auto g = run({kExe, "inspect", "--json", kFox.string()});
  auto c = run({kExe, "inspect", "--json", kCharacter});
  ASSERT_EQ(g.status, 0) << g.err;
  ASSERT_EQ(c.status, 0) << c.err;
  const json gj = json::parse(g.out), cj = json::parse(c.out);
  EXPECT_EQ(keys(gj), keys(cj));
  EXPECT_EQ(keys(gj["meshes"][0]), keys(cj["meshes"][0]));
  EXPECT_EQ(keys(gj["clips"][0]), keys(cj["clips"][0]));
  EXPECT_EQ(gj["format"], "gltf");
  EXPECT_EQ(gj["meshes"][0]["vertices"], 1728);
}

TEST(GltfCli, ErrorIsOneLineWithAJsonPointer) {
  const auto p = outDir() / "bad.gltf";
  std::ofstream(p) << R"({"asset": {"version": "2.0"}, "nodes": [{"children": [1]}, {"children": [0]}]})";
  auto r = run({kExe, "inspect", p.string()});
  EXPECT_EQ(r.status, 1);
  ASSERT_EQ(r.errLines().size(), 1u) << r.err;
  EXPECT_EQ(r.errLines()[0].rfind("ossa: error: " + p.string() + ": /nodes/", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("a node cycle"), std::string::npos);
}

TEST(GltfCli, GltfClipPlaysOnAColladaCharacterByJointName) {
  // One rotation channel on upperarm_L (a joint of assets/character.dae), 90 degrees about z at t = 1.
  const auto p = outDir() / "wave.gltf";
  std::ofstream(p) << R"({"asset":{"version":"2.0"},
    "nodes":[{"name":"root","children":[1]},{"name":"chest","children":[2]},{"name":"upperarm_L"}],
    "buffers":[{"byteLength":40,"uri":"data:application/octet-stream;base64,AAAAAAAAgD8AAAAAAAAAAAAAAAAAAIA/AAAAAAAAAAD0BDU/9AQ1Pw=="}],
    "bufferViews":[{"buffer":0,"byteLength":8},{"buffer":0,"byteOffset":8,"byteLength":32}],
    "accessors":[{"bufferView":0,"componentType":5126,"type":"SCALAR","count":2},
                 {"bufferView":1,"componentType":5126,"type":"VEC4","count":2}],
    "animations":[{"name":"gltfwave","samplers":[{"input":0,"output":1}],
                   "channels":[{"sampler":0,"target":{"node":2,"path":"rotation"}}]}]})";
  auto a = run({kExe, "pose", kCharacter, "--clips", p.string(), "--clip", "gltfwave", "--time", "0"});
  auto b = run({kExe, "pose", kCharacter, "--clips", p.string(), "--clip", "gltfwave", "--time", "1"});
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const json pa = json::parse(a.out)["meshes"][0]["positions"], pb = json::parse(b.out)["meshes"][0]["positions"];
  ASSERT_EQ(pa.size(), pb.size());
  std::size_t moved = 0;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    const double d = std::hypot(pa[i][0].get<double>() - pb[i][0].get<double>(), pa[i][1].get<double>() - pb[i][1].get<double>(),
                                pa[i][2].get<double>() - pb[i][2].get<double>());
    if (d > 1e-3) ++moved;
  }
  // The left arm moves (its vertices, a few hundred), the rest of the body does not.
  EXPECT_GT(moved, 100u);
  EXPECT_LT(moved, pa.size() / 2);
}

TEST(GltfCli, FoxRendersAThumbnail) {
  if (!std::filesystem::exists(kFox)) GTEST_SKIP() << "no corpus";
  const auto png = outDir() / "fox.png";
  std::filesystem::remove(png);
  auto r = run({kExe, "render", kFox.string(), "--thumbnail", png.string(), "--validate"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["vertices"], 1728);
  // The fox covers a good part of the frame (framed), not an empty image.
  const auto& b = j["bounds_px"];
  EXPECT_GT(b[2].get<double>() - b[0].get<double>(), 100.0);
  EXPECT_GT(b[3].get<double>() - b[1].get<double>(), 100.0);
  EXPECT_TRUE(std::filesystem::exists(png));
}

}  // namespace
}  // namespace ossa::test
