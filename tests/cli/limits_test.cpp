// --limits FILE and render --timeout: each limit at its value passes
// and one below the model's count fails with one line naming the limit and the
// value, exit status 1 and no output file; a bad limits file is one line with
// the JSON pointer of what is wrong.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "ossa/assets/image_io.hpp"
#include "ossa/assets/importer.hpp"
#include "ossa/collada/collada_importer.hpp"
#include "support/process.hpp"

namespace ossa::test {
namespace {

namespace fs = std::filesystem;
const std::string kExe = OSSA_EXE;
const std::string kSample = std::string(OSSA_SOURCE_DIR) + "/assets/character.dae";

fs::path freshDir(const std::string& name) {
  const char* env = std::getenv("OSSA_TEST_OUT");
  fs::path p = (env && *env ? fs::path(env) : fs::temp_directory_path()) / ("limits-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

fs::path writeLimits(const fs::path& dir, const std::string& json) {
  const fs::path p = dir / "limits.json";
  std::ofstream(p) << json;
  return p;
}

/// The one-error-line contract.
void expectOneErrorLine(const ProcessResult& r, const std::string& needle) {
  ASSERT_TRUE(r.exited) << "killed by signal " << r.status << "\n" << r.err;
  EXPECT_EQ(r.status, 1) << r.err;
  ASSERT_EQ(r.errLines().size(), 1u) << r.err;
  EXPECT_TRUE(r.err.starts_with("ossa: error: ")) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << "expected '" << needle << "' in: " << r.err;
}

struct SampleCounts {
  std::uint64_t bytes = 0, vertices = 0, triangles = 0, joints = 0, clips = 0, keys = 0;
};

/// The sample's counts, from an import without limits.
SampleCounts sampleCounts() {
  ImporterRegistry reg;
  reg.add(makeColladaImporter());
  ImportOptions o;
  o.limits = ImportLimits{0, 0, 0, 0, 0, 0, 0.0};
  auto a = reg.import(kSample, o);
  EXPECT_TRUE(a.ok());
  SampleCounts c;
  c.bytes = fs::file_size(kSample);
  if (!a) return c;
  for (const MeshData& m : a->meshes) {
    c.vertices += m.vertexCount();
    c.triangles += m.triangleCount();
  }
  for (bool j : a->skeleton.is_joint) c.joints += j;
  c.clips = a->clips.size();
  for (const ClipData& clip : a->clips)
    for (const JointTrack& t : clip.tracks) c.keys += t.translation.times.size() + t.rotation.times.size() + t.scale.times.size();
  return c;
}

TEST(Limits, EachCountAtTheLimitPassesAndOneLessFails) {
  const SampleCounts c = sampleCounts();
  const std::pair<const char*, std::uint64_t> limits[] = {
      {"max_file_bytes", c.bytes}, {"max_vertices", c.vertices}, {"max_triangles", c.triangles},
      {"max_joints", c.joints},    {"max_clips", c.clips},       {"max_keys", c.keys}};
  const fs::path dir = freshDir("counts");
  for (const auto& [name, count] : limits) {
    SCOPED_TRACE(name);
    ASSERT_GT(count, 1u) << "the sample must have some of each";
    const fs::path f = writeLimits(dir, std::string("{\"") + name + "\": " + std::to_string(count) + "}");
    auto at = run({kExe, "inspect", kSample, "--limits", f.string()});
    EXPECT_TRUE(at.exited && at.status == 0) << at.err;
    writeLimits(dir, std::string("{\"") + name + "\": " + std::to_string(count - 1) + "}");
    auto past = run({kExe, "inspect", kSample, "--limits", f.string()});
    expectOneErrorLine(past, std::string(name) + " = " + std::to_string(count - 1));
    EXPECT_NE(past.err.find(kSample), std::string::npos) << past.err;
    EXPECT_TRUE(past.out.empty()) << past.out;
  }
}

TEST(Limits, ZeroMeansNoLimit) {
  const fs::path dir = freshDir("zero");
  const fs::path f = writeLimits(dir, R"({"max_vertices": 0, "max_triangles": 0, "max_file_bytes": 0, "import_seconds": 0})");
  auto r = run({kExe, "inspect", kSample, "--limits", f.string()});
  EXPECT_TRUE(r.exited && r.status == 0) << r.err;
}

TEST(Limits, ImportSeconds) {
  const fs::path dir = freshDir("seconds");
  const fs::path f = writeLimits(dir, R"({"import_seconds": 600})");
  auto ok = run({kExe, "inspect", kSample, "--limits", f.string()});
  EXPECT_TRUE(ok.exited && ok.status == 0) << ok.err;
  // A microsecond: reading the file alone takes longer.
  writeLimits(dir, R"({"import_seconds": 1e-6})");
  auto late = run({kExe, "inspect", kSample, "--limits", f.string()});
  expectOneErrorLine(late, "import_seconds = 1e-06 s");
}

TEST(Limits, ThumbnailOverALimitWritesNothing) {
  const fs::path dir = freshDir("thumb");
  const fs::path f = writeLimits(dir, R"({"max_triangles": 100})");
  const fs::path out = dir / "t.png";
  auto r = run({kExe, "render", kSample, "--thumbnail", out.string(), "--size", "32x32", "--limits", f.string()});
  expectOneErrorLine(r, "max_triangles = 100");
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1) << "only limits.json";
}

TEST(Limits, RenderTimeoutStopsWithCompleteFramesOnly) {
  const fs::path dir = freshDir("timeout");
  const fs::path out = dir / "frames";
  auto r = run({kExe, "render", kSample, "--out", out.string(), "--size", "32x32", "--frames", "1000000", "--timeout", "30"});
  // 30 s: under ASan the sample's load (LOD errors over every clip's poses) alone took over 6 s.
  expectOneErrorLine(r, "render_seconds = 30 s (--timeout)");
  int frames = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    EXPECT_EQ(e.path().extension(), ".png") << "a temporary file was left: " << e.path();
    auto img = loadImage(e.path());
    EXPECT_TRUE(img.ok()) << e.path() << ": " << (img ? "" : img.error().str());
    ++frames;
  }
  EXPECT_GT(frames, 0);
  EXPECT_LT(frames, 1000000);
}

TEST(Limits, TimeoutFromTheFileAndTheFlagWins) {
  const fs::path dir = freshDir("flagwins");
  const fs::path f = writeLimits(dir, R"({"render_seconds": 1e-6})");
  auto late = run({kExe, "render", kSample, "--thumbnail", (dir / "a.png").string(), "--size", "32x32", "--limits", f.string()});
  expectOneErrorLine(late, "render_seconds = 1e-06 s");
  EXPECT_FALSE(fs::exists(dir / "a.png"));
  auto ok = run({kExe, "render", kSample, "--thumbnail", (dir / "b.png").string(), "--size", "32x32", "--limits", f.string(),
                 "--timeout", "600"});
  EXPECT_TRUE(ok.exited && ok.status == 0) << ok.err;
  EXPECT_TRUE(fs::exists(dir / "b.png"));
}

TEST(Limits, TextureLimitsFromTheFile) {
  const fs::path dir = freshDir("textures");
  const fs::path f = writeLimits(dir, R"({"max_texture_size": 16, "max_texture_memory_mib": 64})");
  auto r = run({kExe, "inspect", kSample, "--json", "--limits", f.string()});
  ASSERT_TRUE(r.exited && r.status == 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["images"].size(), 1u);
  EXPECT_EQ(j["images"][0]["width"], 16);
  EXPECT_EQ(j["images"][0]["source_width"], 256);
}

struct BadFile {
  const char* json;
  const char* message;
};

TEST(Limits, BadFilesAreOneLineWithTheJsonPointer) {
  const fs::path dir = freshDir("bad");
  const BadFile cases[] = {
      {R"({"max_vertex": 10})", "/max_vertex: unknown limit"},
      {R"({"max_vertices": -1})", "/max_vertices: must be a whole number"},
      {R"({"max_vertices": 1.5})", "/max_vertices: must be a whole number"},
      {R"({"max_vertices": "10"})", "/max_vertices: must be a whole number"},
      {R"({"import_seconds": -2})", "/import_seconds: must be a number of seconds"},
      {R"({"max_texture_size": 20000})", "/max_texture_size: must be a whole number from 0 to 16384"},
      {R"({"a/b~c": 1})", "/a~1b~0c: unknown limit"},
      {R"([1, 2])", "must be a JSON object"},
      {R"({"max_vertices": )", "not valid JSON"},
  };
  for (const BadFile& c : cases) {
    SCOPED_TRACE(c.json);
    const fs::path f = writeLimits(dir, c.json);
    auto r = run({kExe, "inspect", kSample, "--limits", f.string()});
    expectOneErrorLine(r, f.string() + ": ");
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  }
}

// (The viewer takes --limits too; it needs a display, see view_test.cpp.)
TEST(Limits, EverySubcommandTakesLimits) {
  const fs::path dir = freshDir("every");
  const fs::path f = writeLimits(dir, R"({"max_clips": 1})");
  const std::vector<std::vector<std::string>> commands = {
      {kExe, "inspect", kSample, "--limits", f.string()},
      {kExe, "pose", kSample, "--time", "0", "--limits", f.string()},
      {kExe, "render", kSample, "--out", (dir / "o").string(), "--frames", "1", "--size", "16x16", "--limits", f.string()},
  };
  for (const auto& cmd : commands) {
    SCOPED_TRACE(cmd[1]);
    auto r = run(cmd);
    expectOneErrorLine(r, "max_clips = 1");
  }
  EXPECT_FALSE(fs::exists(dir / "o" / "frame_0000.png"));
}

}  // namespace
}  // namespace ossa::test
