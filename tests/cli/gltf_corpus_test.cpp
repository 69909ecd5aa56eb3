// The glTF corpus: every file under ../shared/corpus-gltf
// (OSSA_GLTF_CORPUS_DIR; assimp's test/models/glTF2 and the Khronos Fox) either
// imports, or fails with the one-line error for the reason its name says. The
// manifest below is the expected outcome of each file, read from the files
// themselves (python over the JSON and buffers, not from the importer): which
// are broken and how, triangle counts after strips and fans are split, joints,
// clips. `ossa inspect --json` runs as a user would run it.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <nlohmann/json.hpp>

#include "support/process.hpp"

namespace ossa::test {
namespace {

namespace fs = std::filesystem;

const fs::path kCorpus = OSSA_GLTF_CORPUS_DIR;

enum class Outcome {
  imports,  ///< exit 0, the JSON of inspect
  fails,    ///< exit 1, one line naming `pointer` and `message`
  either,   ///< a broken file an importer may repair: imports, or fails as `fails` says
};

struct Entry {
  const char* file;
  Outcome outcome;
  const char* pointers = "";  ///< fails/either: the JSON pointer(s) of the error, '|'-separated
  const char* message = "";   ///< fails/either: substring of the error; imports: of one warning ("" = none asked)
  int triangles = -1;         ///< imports: total triangles (-1: not checked; then > 0 unless 0 is said)
  int joints = -1;            ///< imports: joints of the first skinned mesh (-1: not checked)
  int clips = -1;             ///< imports: clips (-1: not checked)
};
void PrintTo(const Entry& e, std::ostream* os) { *os << e.file; }

constexpr Outcome I = Outcome::imports, F = Outcome::fails, E = Outcome::either;
const char* const kPrim = "/meshes/0/primitives/0";

// clang-format off
const Entry kManifest[] = {
  {"fox/Fox.glb",                                                 I, "", "", 576, 23, 1},
  {"assimp/2CylinderEngine-glTF-Binary/2CylinderEngine.glb",      I, "", "", -1, -1, 0},
  {"assimp/AnimatedMorphCube/glTF/AnimatedMorphCube.gltf",        I, "", "", 12, -1, 1},
  {"assimp/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf", I, "", "", 12, -1, 1},
  {"assimp/AnimatedMorphSphere/glTF/AnimatedMorphSphere.gltf",    I, "", "", 960, -1, 1},
  {"assimp/BoxBadNormals-glTF-Binary/BoxBadNormals.glb",          I, "", "", 12, -1, 0},  // zero and short normals
  {"assimp/BoxTexcoords-glTF/boxTexcoords.gltf",                  I, "", "", 12, -1, 0},
  {"assimp/BoxTextured-glTF-Binary/BoxTextured.glb",              I, "", "", 12, -1, 0},
  {"assimp/BoxTextured-glTF-Embedded/BoxTextured.gltf",           I, "", "", 12, -1, 0},
  {"assimp/BoxTextured-glTF/BoxTextured.gltf",                    I, "", "", 12, -1, 0},
  {"assimp/BoxTextured-glTF-pbrSpecularGlossiness/BoxTextured.gltf", I, "", "", 12, -1, 0},  // converted, no warning
  {"assimp/BoxTextured-glTF-techniqueWebGL/BoxTextured.gltf",     F, "/extensionsRequired/0|/extensionsRequired", "KHR_technique_webgl"},
  {"assimp/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb",    F, "/meshes/0/primitives/0/attributes/POSITION|/accessors/2", "finite"},
  {"assimp/ClearCoat-glTF/ClearCoatTest.gltf",                    I, "", "KHR_materials_clearcoat", -1, -1, 0},
  // 35 vertices / 35 indices of TRIANGLES (and LINES) primitives: not a multiple of 3.
  {"assimp/IncorrectVertexArrays/Cube.gltf",                      E, "/meshes/1/primitives/0", ""},
  {"assimp/IndexOutOfRange/AllIndicesOutOfRange.gltf",            F, "/meshes/0/primitives/0/indices", "out of range"},
  {"assimp/IndexOutOfRange/IndexOutOfRange.gltf",                 F, "/meshes/0/primitives/0/indices", "out of range"},
  {"assimp/MissingBin/BoxTextured.gltf",                          F, "/buffers/0/uri|/buffers/0", "BoxTextured0.bin"},
  {"assimp/MorphPrimitivesTest/glTF/MorphPrimitivesTest.gltf",    I, "", "", 32, -1, 0},
  {"assimp/MorphStressTest/glTF/MorphStressTest.gltf",            I, "", "", 2412, -1, 3},
  {"assimp/RecursiveNodes/RecursiveNodes.gltf",                   F, "/nodes/0/children/0|/nodes/1/children/0|/nodes/0|/nodes/1", "cycle"},
  {"assimp/SchemaFailures/sceneWrongType.gltf",                   F, "/scene", ""},
  {"assimp/SimpleMorph/glTF/SimpleMorph.gltf",                    I, "", "", 1, -1, 1},
  {"assimp/TestNoRootNode/NoScene.gltf",                          E, "/scene", ""},  // "scene": 0 and no scenes
  {"assimp/TestNoRootNode/SceneWithoutNodes.gltf",                I, "", "", 0, -1, 0},
  {"assimp/cameras/Cameras.gltf",                                 I, "", "", -1, -1, 0},
  {"assimp/draco/2CylinderEngine.gltf",                           F, "/extensionsRequired/0|/extensionsRequired", "KHR_draco_mesh_compression"},
  // The glTF Asset Generator's primitive modes: points and lines are skipped with a warning.
  {"assimp/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf", I, "", "", 0, -1, 0},
  {"assimp/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_01.gltf", I, "", "", 0, -1, 0},
  {"assimp/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_02.gltf", I, "", "", 0, -1, 0},
  {"assimp/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_03.gltf", I, "", "", 0, -1, 0},
  {"assimp/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_04.gltf", I, "", "", 2, -1, 0},  // strip
  {"assimp/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_05.gltf", I, "", "", 2, -1, 0},  // fan
  {"assimp/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_06.gltf", I, "", "", 2, -1, 0},
  {"assimp/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_07.gltf", I, "", "", 0, -1, 0},
  {"assimp/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_08.gltf", I, "", "", 0, -1, 0},
  {"assimp/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_09.gltf", I, "", "", 0, -1, 0},
  {"assimp/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_10.gltf", I, "", "", 0, -1, 0},
  {"assimp/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_11.gltf", I, "", "", 2, -1, 0},  // indexed strip
  {"assimp/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_12.gltf", I, "", "", 2, -1, 0},  // indexed fan
  {"assimp/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_13.gltf", I, "", "", 2, -1, 0},
  {"assimp/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_14.gltf", I, "", "", 2, -1, 0},
  {"assimp/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_15.gltf", I, "", "", 2, -1, 0},
  {"assimp/issue_3269/texcoord_crash.gltf",                       I, "", "", 10, -1, 0},  // TEXCOORD_1 only on one mesh
  {"assimp/simple_skin/quad_skin.glb",                            I, "", "more than 4 influences", 2, 10, 0},  // up to 10 (JOINTS_0..2)
  {"assimp/simple_skin/simple_skin.gltf",                         I, "", "", 8, 2, 1},
  {"assimp/textureTransform/TextureTransformTest.gltf",           I, "", "", -1, -1, 0},  // read, no warning
  // wrong JSON types: the error names the value (a wrong type in a property Ossa
  // does not read, a scene's name or a normal texture, may be ignored)
  {"assimp/wrongTypes/badArray.gltf",                             F, "/meshes/0/primitives", ""},
  {"assimp/wrongTypes/badExtension.gltf",                         E, "/materials/0/pbrMetallicRoughness/baseColorTexture/extensions/KHR_texture_transform", ""},
  {"assimp/wrongTypes/badNumber.gltf",                            E, "/materials/0/normalTexture/scale|/materials/0/normalTexture|/materials/0/normalTexture/index", ""},
  {"assimp/wrongTypes/badObject.gltf",                            F, "/materials/0/pbrMetallicRoughness", ""},
  {"assimp/wrongTypes/badString.gltf",                            E, "/scenes/0/name", ""},
  {"assimp/wrongTypes/badUint.gltf",                              F, "/materials/0/pbrMetallicRoughness/baseColorTexture/index", ""},
};
// clang-format on

std::string describe(const ProcessResult& r) {
  std::ostringstream s;
  s << (r.exited ? "exit " : "killed by signal ") << r.status << "\n--- stderr ---\n" << r.err.substr(0, 3000)
    << "\n--- stdout ---\n" << r.out.substr(0, 600);
  return s.str();
}

bool namesPointer(const std::string& line, const std::string& pointers) {
  std::stringstream alternatives(pointers);
  for (std::string p; std::getline(alternatives, p, '|');)
    if (line.find(": " + p + ": ") != std::string::npos) return true;
  return false;
}

void expectFailure(const ProcessResult& r, const fs::path& path, const Entry& e) {
  EXPECT_EQ(r.status, 1) << describe(r);
  ASSERT_EQ(r.errLines().size(), 1u) << "exactly one stderr line\n" << describe(r);
  const std::string line = r.errLines()[0];
  EXPECT_TRUE(line.starts_with("ossa: error: " + path.string() + ":")) << describe(r);
  EXPECT_EQ(line.find("no importer for"), std::string::npos) << "the glTF importer must take the file\n" << describe(r);
  EXPECT_TRUE(namesPointer(line, e.pointers)) << "expected the JSON pointer " << e.pointers << "\n" << describe(r);
  EXPECT_NE(line.find(e.message), std::string::npos) << "expected '" << e.message << "'\n" << describe(r);
  EXPECT_TRUE(r.out.empty()) << "no partial output\n" << describe(r);
}

void expectImport(const ProcessResult& r, const Entry& e) {
  ASSERT_EQ(r.status, 0) << describe(r);
  const auto j = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << "inspect --json wrote JSON\n" << describe(r);
  EXPECT_EQ(j["format"], "gltf");
  long triangles = 0;
  int joints = -1;
  for (const auto& m : j["meshes"]) {
    triangles += m["triangles"].get<long>();
    EXPECT_GT(m["vertices"].get<long>(), 0);
    EXPECT_GE(m["max_influences"].get<int>(), 1);
    EXPECT_LE(m["max_influences"].get<int>(), 4);
    if (joints < 0 && m["skinned"].get<bool>()) joints = m["joints"].get<int>();
  }
  if (e.triangles >= 0) {
    EXPECT_EQ(triangles, e.triangles);
  } else {
    EXPECT_GT(triangles, 0);
  }
  if (e.joints >= 0) {
    EXPECT_EQ(joints, e.joints) << "joints of the first skinned mesh";
  }
  if (e.clips >= 0) {
    EXPECT_EQ(j["clips"].size(), static_cast<std::size_t>(e.clips));
  }
  if (*e.message) {
    bool warned = false;
    for (const auto& w : j["warnings"]) warned = warned || w.get<std::string>().find(e.message) != std::string::npos;
    EXPECT_TRUE(warned) << "expected a warning with '" << e.message << "'\n" << j["warnings"].dump(1);
  }
}

class GltfCorpus : public ::testing::TestWithParam<Entry> {};

TEST_P(GltfCorpus, ImportsOrFailsForItsReason) {
  const Entry& e = GetParam();
  const fs::path path = kCorpus / e.file;
  if (!fs::exists(kCorpus / "README.md")) GTEST_SKIP() << "glTF corpus not found at " << kCorpus;
  ASSERT_TRUE(fs::exists(path)) << path;
  const ProcessResult r = run({OSSA_EXE, "inspect", "--json", path.string()}, 120);
  ASSERT_TRUE(r.exited) << "no crash, no hang\n" << describe(r);
  if (e.outcome == Outcome::fails || (e.outcome == Outcome::either && r.status != 0)) {
    expectFailure(r, path, e);
  } else if (e.outcome == Outcome::imports) {
    expectImport(r, e);
  } else {
    EXPECT_EQ(r.status, 0) << describe(r);
  }
}

std::string entryName(const ::testing::TestParamInfo<Entry>& info) {
  std::string s = info.param.file;
  s = s.substr(s.find('/') + 1);
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(Files, GltfCorpus, ::testing::ValuesIn(kManifest), entryName);

TEST(GltfCorpusManifest, ListsEveryFile) {
  if (!fs::exists(kCorpus / "README.md")) GTEST_SKIP() << "glTF corpus not found at " << kCorpus;
  std::set<std::string> listed;
  for (const Entry& e : kManifest) listed.insert(e.file);
  std::size_t models = 0;
  for (const auto& f : fs::recursive_directory_iterator(kCorpus)) {
    const std::string ext = f.path().extension().string();
    if (ext != ".gltf" && ext != ".glb") continue;
    ++models;
    EXPECT_TRUE(listed.count(fs::relative(f.path(), kCorpus).generic_string())) << f.path() << " is not in the manifest";
  }
  EXPECT_EQ(models, listed.size());
}

/// The Fox as Assimp 5.2.5 reads it (the corpus README): one skinned mesh of
/// 576 triangles, 23 joints, one clip; its embedded PNG is decoded.
TEST(GltfCorpusFox, SkinnedAnimatedAndPosable) {
  const fs::path fox = kCorpus / "fox" / "Fox.glb";
  if (!fs::exists(fox)) GTEST_SKIP() << "glTF corpus not found at " << kCorpus;
  const ProcessResult r = run({OSSA_EXE, "inspect", "--json", fox.string()}, 120);
  ASSERT_EQ(r.status, 0) << describe(r);
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["meshes"].size(), 1u);
  EXPECT_TRUE(j["meshes"][0]["skinned"].get<bool>());
  EXPECT_EQ(j["skeleton"]["joints"], 23);
  ASSERT_EQ(j["clips"].size(), 1u);
  EXPECT_EQ(j["clips"][0]["name"], "Armature|Take 001|BaseLayer");
  EXPECT_GT(j["clips"][0]["end"].get<double>(), j["clips"][0]["start"].get<double>());
  // The pose half-way through the clip differs from the rest pose.
  const double mid = 0.5 * (j["clips"][0]["start"].get<double>() + j["clips"][0]["end"].get<double>());
  const ProcessResult p = run({OSSA_EXE, "pose", fox.string(), "--time", std::to_string(mid)}, 120);
  ASSERT_EQ(p.status, 0) << describe(p);
  const auto pose = nlohmann::json::parse(p.out);
  const auto& pos = pose["meshes"][0]["positions"];
  const auto& rest = pose["meshes"][0]["rest"];
  ASSERT_EQ(pos.size(), rest.size());
  double moved = 0, lo[3] = {1e30, 1e30, 1e30}, hi[3] = {-1e30, -1e30, -1e30};
  for (std::size_t i = 0; i < pos.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const double r0 = rest[i][k].get<double>();
      moved = std::max(moved, std::abs(pos[i][k].get<double>() - r0));
      lo[k] = std::min(lo[k], r0);
      hi[k] = std::max(hi[k], r0);
    }
  const double size = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  EXPECT_GT(size, 0.0);
  EXPECT_GT(moved, 0.01 * size) << "the pose half-way through the walk is the rest pose";
}

}  // namespace
}  // namespace ossa::test
