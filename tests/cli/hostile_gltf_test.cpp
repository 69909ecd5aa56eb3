// Hostile and broken glTF files, end to end: `ossa inspect` of
// each file in tests/hostile/gltf/ (regenerate with make_hostile_gltf.py) must
// exit with status exactly 1 (never a signal or a hang) and print exactly one
// stderr line `ossa: error: FILE: /json/pointer: message`, and nothing on
// stdout. The JSON nesting bomb and the glb truncations are generated here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/process.hpp"

namespace ossa::test {
namespace {

namespace fs = std::filesystem;

const fs::path kDir = fs::path(OSSA_SOURCE_DIR) / "tests" / "hostile" / "gltf";

fs::path scratch(const std::string& name) {
  const char* env = std::getenv("OSSA_TEST_OUT");
  fs::path p = fs::path(env && *env ? env : "test_out") / "hostile_gltf" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

void writeFile(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string describe(const ProcessResult& r) {
  std::ostringstream s;
  s << (r.exited ? "exit " : "killed by signal ") << r.status << ", " << r.max_rss_kb / 1024 << " MiB peak\n--- stderr ---\n"
    << r.err.substr(0, 3000) << "\n--- stdout ---\n" << r.out.substr(0, 1000);
  return s.str();
}

ProcessResult inspect(const fs::path& file) { return run({OSSA_EXE, "inspect", file.string()}, 60); }

/// Exit 1 by exit(), one stderr line "ossa: error: FILE: ..." (or "FILE:LINE: ..."
/// for JSON syntax) holding one of `pointers` ('|'-separated; "" = any) as
/// "POINTER: " and one of `messages` ('|'-separated); stdout empty.
bool holdsOneOf(const std::string& line, const std::string& alternatives, const std::string& before, const std::string& after) {
  std::stringstream ss(alternatives);
  for (std::string a; std::getline(ss, a, '|');)
    if (line.find(before + a + after) != std::string::npos) return true;
  return alternatives.empty();
}

void expectCleanError(const ProcessResult& r, const fs::path& file, const std::string& pointers, const std::string& messages) {
  ASSERT_TRUE(r.exited) << "no crash, no hang\n" << describe(r);
  EXPECT_EQ(r.status, 1) << describe(r);
  ASSERT_EQ(r.errLines().size(), 1u) << "stderr must be exactly one line\n" << describe(r);
  const std::string line = r.errLines()[0];
  EXPECT_TRUE(line.starts_with("ossa: error: " + file.string() + ":")) << describe(r);
  EXPECT_TRUE(r.out.empty()) << "no partial output\n" << describe(r);
  EXPECT_EQ(line.find("no importer for"), std::string::npos) << "the glTF importer must take the file\n" << describe(r);
  EXPECT_TRUE(holdsOneOf(line, pointers, ": ", ": ")) << "expected the JSON pointer " << pointers << "\n" << describe(r);
  EXPECT_TRUE(holdsOneOf(line, messages, "", "")) << "expected '" << messages << "'\n" << describe(r);
  EXPECT_EQ(line.find("root:x:0:0"), std::string::npos) << "nothing of /etc/passwd may show";
  EXPECT_LT(r.max_rss_kb, 400L * 1024) << "a broken 2 KiB file never needs much memory\n" << describe(r);
}

struct Case {
  const char* file;
  const char* pointers;  ///< JSON pointer(s) the error names, '|'-separated alternatives; "" = none (container errors)
  const char* message;   ///< substring of the error line, '|'-separated alternatives
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.file; }

// clang-format off
const Case kCases[] = {
  // the glb container
  {"glb_bad_magic.glb",               "", "magic|invalid JSON"},  // 'glTX': not a glb, so read as JSON
  {"glb_version_1.glb",               "", "version 1"},
  {"glb_length_past_end.glb",         "", "length"},
  {"glb_json_chunk_past_end.glb",     "", "chunk"},
  {"glb_bin_chunk_past_end.glb",      "", "chunk"},
  {"glb_truncated_in_bin.glb",        "", ""},
  {"glb_truncated_header.glb",        "", ""},
  {"glb_first_chunk_not_json.glb",    "", "JSON"},
  // JSON syntax, types and required properties
  {"empty.gltf",                      "", ""},
  {"not_json.gltf",                   "", "JSON"},
  {"asset_version_1.gltf",            "/asset/version", "1.0"},
  {"asset_missing.gltf",              "", "asset"},
  {"wrong_type_count.gltf",           "/accessors/0/count", ""},
  {"wrong_type_nodes.gltf",           "/nodes", "array"},
  {"missing_component_type.gltf",     "/accessors/0|/accessors/0/componentType", "componentType"},
  {"missing_buffer_length.gltf",      "/buffers/0|/buffers/0/byteLength", "byteLength"},
  {"accessor_type_vec5.gltf",         "/accessors/0/type", "VEC5"},
  // counts and bounds: checked before any read
  {"accessor_count_huge.gltf",        "/accessors/0|/meshes/0/primitives/0/attributes/POSITION", "past the end of bufferView 0"},
  {"accessor_count_negative.gltf",    "/accessors/0/count", ""},
  {"accessor_past_view.gltf",         "/accessors/0|/meshes/0/primitives/0/attributes/POSITION", "past the end of bufferView 0"},
  {"accessor_view_missing.gltf",      "/accessors/0/bufferView", "99"},
  {"view_past_buffer.gltf",           "/bufferViews/0", "past the end of buffer 0"},
  {"view_stride_too_small.gltf",      "/bufferViews/0/byteStride|/accessors/0|/meshes/0/primitives/0/attributes/POSITION", "byteStride"},
  {"buffer_length_huge.gltf",         "/buffers/0|/buffers/0/byteLength", ""},
  {"buffer_shorter_than_declared.gltf", "/buffers/0|/buffers/0/byteLength|/buffers/0/uri", ""},
  {"index_out_of_range.gltf",         "/meshes/0/primitives/0/indices", "out of range"},
  {"mesh_index_missing.gltf",         "/nodes/3/mesh", "5"},
  {"material_index_missing.gltf",     "/meshes/0/primitives/0/material", "7"},
  // numbers
  {"nan_inverse_bind.gltf",           "/skins/0/inverseBindMatrices|/accessors/6", "NaN|not a finite number"},
  {"inf_position.gltf",               "/meshes/0/primitives/0/attributes/POSITION|/accessors/0", "infinite|not a finite number"},
  {"inf_translation.gltf",            "", ""},  // 1e999: read as infinity, or refused as a number
  {"translation_not_a_number.gltf",   "/nodes/2/translation|/nodes/2/translation/1", ""},
  // URIs: nothing outside the model's folder is read
  {"buffer_uri_parent.gltf",          "/buffers/0/uri", "leaves the model's folder"},
  {"buffer_uri_absolute.gltf",        "/buffers/0/uri", "absolute"},
  {"buffer_uri_missing.gltf",         "/buffers/0/uri", "no_such.bin"},
  {"buffer_bad_base64.gltf",          "/buffers/0/uri", "base64"},
  // the node hierarchy
  {"node_cycle.gltf",                 "/nodes/1/children/0|/nodes/2/children/0|/nodes/1|/nodes/2", "cycle"},
  {"node_own_parent.gltf",            "/nodes/1/children/0|/nodes/1", "cycle"},
  {"node_two_parents.gltf",           "/nodes/0/children/1|/nodes/1/children/0|/nodes/2", "parent"},
  {"node_child_missing.gltf",         "/nodes/1/children/1", "40|not the index of a node"},
  {"skin_joint_out_of_range.gltf",    "/skins/0/joints/1", "99|not the index of a node"},
  {"skin_ibm_count_short.gltf",       "/skins/0/inverseBindMatrices", ""},
  {"extension_required.gltf",         "/extensionsRequired/0|/extensionsRequired", "KHR_draco_mesh_compression"},
  // animation
  {"anim_input_not_increasing.gltf",  "/animations/0/samplers/0/input|/animations/0/samplers/0", "increasing"},
  {"anim_count_mismatch.gltf",        "/animations/0/samplers/0|/animations/0/samplers/0/output", ""},
  {"anim_target_node_missing.gltf",   "/animations/0/channels/0/target/node", "12"},
  {"anim_sampler_missing.gltf",       "/animations/0/channels/0/sampler", "3"},
};
// clang-format on

class HostileGltf : public ::testing::TestWithParam<Case> {};

TEST_P(HostileGltf, InspectGivesOneClearLine) {
  const Case& c = GetParam();
  const fs::path file = kDir / c.file;
  ASSERT_TRUE(fs::exists(file)) << file << " (run tests/hostile/gltf/make_hostile_gltf.py)";
  expectCleanError(inspect(file), file, c.pointers, c.message);
}

std::string caseName(const ::testing::TestParamInfo<Case>& info) {
  std::string s = info.param.file;
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(Files, HostileGltf, ::testing::ValuesIn(kCases), caseName);

// The twins every hostile file is derived from import cleanly: what breaks
// the others is the one change each makes.
TEST(HostileGltfValid, BothTwinsImport) {
  for (const char* name : {"valid.gltf", "valid.glb"}) {
    const ProcessResult r = inspect(kDir / name);
    ASSERT_TRUE(r.exited) << name << "\n" << describe(r);
    EXPECT_EQ(r.status, 0) << name << "\n" << describe(r);
    EXPECT_NE(r.out.find("meshes: 1"), std::string::npos) << name << "\n" << describe(r);
    EXPECT_NE(r.out.find("clips: 1"), std::string::npos) << name << "\n" << describe(r);
    EXPECT_NE(r.out.find("bend"), std::string::npos) << name << "\n" << describe(r);
    EXPECT_NE(r.out.find("warnings: 0"), std::string::npos) << name << "\n" << describe(r);
  }
}

TEST(HostileGltfValid, EveryFileInTheFolderHasACase) {
  std::set<std::string> listed{"valid.gltf", "valid.glb"};
  for (const Case& c : kCases) listed.insert(c.file);
  std::size_t models = 0;
  for (const auto& e : fs::directory_iterator(kDir)) {
    const std::string ext = e.path().extension().string();
    if (ext != ".gltf" && ext != ".glb") continue;
    ++models;
    EXPECT_TRUE(listed.count(e.path().filename().string())) << e.path() << " has no entry in kCases";
  }
  EXPECT_GE(models, 40u);
}

/// 100 000 nested arrays in an `extras` value: no stack overflow, one clear line.
TEST(HostileGltfGenerated, JsonNestingBomb) {
  const std::string valid = test::slurp(kDir / "valid.gltf");
  const auto at = valid.find("\"asset\": {");
  ASSERT_NE(at, std::string::npos);
  std::string text = valid;
  text.insert(at, "\"extras\": " + std::string(100000, '[') + std::string(100000, ']') + ",\n ");
  const fs::path f = scratch("bomb") / "nesting_bomb.gltf";
  writeFile(f, text);
  expectCleanError(inspect(f), f, "", "");
}

/// valid.glb cut at 24 offsets: in the header, in each chunk header, inside the
/// JSON and inside the BIN chunk. Each is one clear line, never a crash.
TEST(HostileGltfGenerated, GlbTruncatedAtManyOffsets) {
  const std::string glb = test::slurp(kDir / "valid.glb");
  ASSERT_GT(glb.size(), 100u);
  std::uint32_t json_len = 0;
  std::memcpy(&json_len, glb.data() + 12, 4);
  std::vector<std::size_t> offsets{0, 1, 4, 11, 12, 15, 19, 20, 21, 20 + json_len / 2, 20 + json_len - 1, 20 + json_len,
                                   24 + json_len, 28 + json_len, glb.size() - 1};
  for (std::size_t i = 1; offsets.size() < 24; ++i) offsets.push_back(glb.size() * i / 10);
  const fs::path dir = scratch("truncated");
  for (std::size_t off : offsets) {
    SCOPED_TRACE("truncated at byte " + std::to_string(off));
    const fs::path f = dir / ("truncated_" + std::to_string(off) + ".glb");
    writeFile(f, glb.substr(0, off));
    expectCleanError(inspect(f), f, "", "");
  }
}

/// An accessor that claims 2^32 - 1 elements of a 48-byte buffer view:
/// refused before anything is allocated for it (peak memory stays small).
TEST(HostileGltfGenerated, HugeCountsDoNotAllocate) {
  std::string text = test::slurp(kDir / "valid.gltf");
  const std::string from = "\"count\": 4,";
  std::size_t n = 0;
  for (auto p = text.find(from); p != std::string::npos; p = text.find(from, p + 1), ++n)
    text.replace(p, from.size(), "\"count\": 4294967295,");
  ASSERT_GE(n, 5u);  // positions, normals, uvs, joints, weights
  const fs::path dir = scratch("huge");
  fs::copy_file(kDir / "valid.bin", dir / "valid.bin");
  fs::copy_file(kDir / "tex.png", dir / "tex.png");
  writeFile(dir / "huge_counts.gltf", text);
  const ProcessResult r = inspect(dir / "huge_counts.gltf");
  expectCleanError(r, dir / "huge_counts.gltf", "", "past the end of bufferView");
}

}  // namespace
}  // namespace ossa::test
