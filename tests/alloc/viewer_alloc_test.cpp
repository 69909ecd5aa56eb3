// The windowed run of the allocation count: `ossa view` on its own X server, with the
// HUD, scripted clip switches, speed changes, pause, skeleton lines and the help window,
// under support/malloc_count_preload.cpp, which counts malloc and operator new on every
// thread inside a time window. Every action is first done once during a warm-up (the
// first play of each clip measures its level-of-detail errors on the worker, which
// allocates); in the counted window the same actions again must allocate nothing in the
// program's own code (the engine, the app and Dear ImGui, all linked into `ossa`).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "ossa/gpu/gpu.hpp"

#if defined(OSSA_EXE) && defined(OSSA_MALLOC_PRELOAD)
namespace fs = std::filesystem;

namespace {

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Seconds after the viewer's first frame: warm-up, then the counted window [kArm, kDisarm).
constexpr double kArm = 6.0, kDisarm = 11.0;
constexpr const char* kScript =
    "0.3 key N\n0.9 key N\n1.5 key N\n"            // walk, wave, idle: each clip's first play
    "2.0 key K\n2.3 key K\n2.6 key H\n2.9 key H\n"  // skeleton lines, help window
    "3.2 key 2\n3.5 key SPACE\n3.8 key SPACE\n4.1 key KP_ADD\n4.4 key KP_SUBTRACT\n4.7 key B\n"
    "6.5 key N\n7.0 key N\n7.5 key B\n8.0 key 3\n8.3 key K\n8.6 key K\n"  // counted
    "9.0 key H\n9.3 key H\n9.6 key SPACE\n9.9 key SPACE\n10.2 key KP_ADD\n10.5 key KP_SUBTRACT\n"
    "11.5 key Q\n";

struct Counts {
  unsigned long long engine = 0, all = 0, frames = 0;
  bool read = false;
};

Counts readCounts(const fs::path& p) {
  Counts c;
  std::ifstream in(p);
  std::string w1, w2, w3;
  c.read = static_cast<bool>(in >> w1 >> c.engine >> w2 >> c.all >> w3 >> c.frames) && w1 == "engine";
  return c;
}

TEST(ViewerAlloc, HudAndClipSwitchesAllocateNothingInTheProgramAfterWarmUp) {
  if (!ossa::gpu::Gpu::available()) GTEST_SKIP() << "no Vulkan device on this machine";
  ASSERT_EQ(std::system("command -v Xvfb >/dev/null 2>&1"), 0) << "Xvfb is missing (scripts/setup.sh installs xvfb)";
  const char* env = std::getenv("OSSA_TEST_OUT");
  const fs::path dir = fs::path(env ? env : fs::temp_directory_path().string()) / "viewer_alloc";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "script.txt") << kScript;
  const fs::path counts = dir / "counts.txt";
  char window[96];
  std::snprintf(window, sizeof window, "OSSA_ALLOC_ARM_S=%.1f OSSA_ALLOC_DISARM_S=%.1f", kArm, kDisarm);
  const std::string cmd = "timeout -k 5 300 " + quote(OSSA_X_SESSION) + " -- env LD_PRELOAD=" + quote(OSSA_MALLOC_PRELOAD) +
                          " OSSA_ALLOC_OUT=" + quote(counts.string()) + " " + window + " " + quote(OSSA_EXE) +
                          " view " + quote(std::string(OSSA_SOURCE_DIR) + "/assets/character.dae") +
                          " --size 640x360 --script " + quote((dir / "script.txt").string()) + " >" +
                          quote((dir / "out.txt").string()) + " 2>" + quote((dir / "err.txt").string()) + " </dev/null";
  const int raw = std::system(cmd.c_str());
  std::stringstream err;
  err << std::ifstream(dir / "err.txt").rdbuf();
  ASSERT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0) << "ossa view failed (" << raw << "):\n" << err.str();
  const Counts c = readCounts(counts);
  ASSERT_TRUE(c.read) << "no counts in " << counts << "\n" << err.str();
  EXPECT_GE(c.frames, 10u) << "frames drawn in the counted window";
  EXPECT_GE(c.all, 1u) << "the driver's own allocations reach the counter (it is armed)";
  EXPECT_EQ(c.engine, 0u) << "allocations by the program's own code over " << c.frames << " frames";
  std::printf("[ alloc    ] view, %llu frames with clip switches and the HUD: program %llu, whole process %llu\n",
              c.frames, c.engine, c.all);
}

}  // namespace
#endif
