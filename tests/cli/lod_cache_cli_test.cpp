// `--cache DIR|off`: render keeps the levels of detail in the folder it is given, reads
// them back on the next run, and warns about (and rebuilds) a damaged entry.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/process.hpp"

namespace ossa {
namespace {

namespace fs = std::filesystem;

const std::string kExe = OSSA_EXE;
const std::string kSample = std::string(OSSA_SOURCE_DIR) + "/assets/character.dae";

fs::path scratch(const std::string& name) {
  const char* env = std::getenv("OSSA_TEST_OUT");
  fs::path p = fs::path(env ? env : "test_out") / "cli_cache" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::vector<fs::path> entries(const fs::path& dir) {
  std::vector<fs::path> out;
  if (fs::exists(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".lod") out.push_back(e.path());
  return out;
}

/// The "ossa: warning:" lines of a run (render also reports its progress on stderr).
std::vector<std::string> warnings(const test::ProcessResult& r) {
  std::vector<std::string> out;
  for (const std::string& l : r.errLines())
    if (l.rfind("ossa: warning: ", 0) == 0) out.push_back(l);
  return out;
}

test::ProcessResult renderOnce(const fs::path& out, const std::string& cache) {
  return test::run({kExe, "render", kSample, "--out", out.string(), "--frames", "1", "--size", "64x48", "--cache", cache});
}

TEST(LodCacheCli, RenderKeepsTheLevelsInTheFolderItIsGivenAndWarnsAboutADamagedOne) {
  const fs::path dir = scratch("keep");
  const fs::path cache = dir / "cache";
  auto first = renderOnce(dir / "a", cache.string());
  ASSERT_TRUE(first.exited && first.status == 0) << first.err;
  const auto made = entries(cache);
  ASSERT_EQ(made.size(), 1u) << "one entry for the sample's one mesh";
  EXPECT_TRUE(warnings(first).empty()) << first.err;

  std::ofstream(made[0], std::ios::binary | std::ios::trunc) << "not an entry";
  auto second = renderOnce(dir / "b", cache.string());
  ASSERT_TRUE(second.exited && second.status == 0) << second.err;
  ASSERT_EQ(warnings(second).size(), 1u) << second.err;
  EXPECT_NE(second.err.find(made[0].filename().string()), std::string::npos) << second.err;
  EXPECT_GT(fs::file_size(made[0]), 1000u) << "the rebuilt entry replaced the damaged one";

  auto third = renderOnce(dir / "c", cache.string());
  ASSERT_TRUE(third.exited && third.status == 0) << third.err;
  EXPECT_TRUE(warnings(third).empty()) << third.err;
}

TEST(LodCacheCli, TheDefaultFolderIsUnderXdgCacheHomeAndCacheOffWritesNothing) {
  const fs::path dir = scratch("default");
  const std::string xdg = "XDG_CACHE_HOME=" + fs::absolute(dir / "xdg").string();
  auto render = [&](const std::string& out, std::vector<std::string> extra) {
    std::vector<std::string> argv = {"/usr/bin/env", xdg, kExe, "render", kSample, "--out", (dir / out).string(),
                                     "--frames", "1", "--size", "64x48"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return test::run(argv);
  };
  auto off = render("a", {"--cache", "off"});
  ASSERT_TRUE(off.exited && off.status == 0) << off.err;
  EXPECT_TRUE(entries(dir / "xdg" / "ossa").empty()) << "--cache off wrote an entry";
  auto on = render("b", {});
  ASSERT_TRUE(on.exited && on.status == 0) << on.err;
  EXPECT_EQ(entries(dir / "xdg" / "ossa").size(), 1u) << "the default folder is $XDG_CACHE_HOME/ossa";
}

}  // namespace
}  // namespace ossa
