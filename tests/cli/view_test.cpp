// `ossa view` under a real X server (its own Xvfb, tests/support/x-session.sh) with scripted
// input: screenshots taken by the program show the character, the HUD and a
// clip change; resizing and minimizing do not break it; errors are one line.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
#include <chrono>

#include "ossa/assets/image_io.hpp"
#include "ossa/gpu/gpu.hpp"

namespace fs = std::filesystem;

namespace {

struct RunResult {
  int status = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

fs::path outDir(const std::string& name) {
  const char* env = std::getenv("OSSA_TEST_OUT");
  fs::path dir = fs::path(env ? env : fs::temp_directory_path().string()) / "view" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// Exit status of a viewer run that `timeout` stopped (coreutils' convention).
constexpr int kTimedOut = 124;
/// Exit status of tests/support/x-session.sh when the X server or the window
/// manager was not ready within its bound.
constexpr int kXNotReady = 125;

/// Where a viewer run gets its window system.
enum class Screen {
  none,      ///< no DISPLAY at all
  x,         ///< its own Xvfb, ready before the viewer starts
  x_wm,      ///< its own Xvfb and openbox, both ready (openbox has mapped a probe window)
  stuck_wm,  ///< its own Xvfb and a window manager that never maps a window
};

std::string screenPrefix(Screen s) {
  const std::string session = quote(OSSA_X_SESSION);
  switch (s) {
    case Screen::none: return "env -u DISPLAY -u WAYLAND_DISPLAY";
    case Screen::x: return session + " --";
    case Screen::x_wm: return session + " --wm --";
    case Screen::stuck_wm: return session + " -- " + quote(OSSA_STUCK_WM);
  }
  return "";
}

/// Bound on a whole viewer run, X server and window manager included (x-session.sh
/// may start them up to three times, 30 s for each wait).
constexpr int kRunSeconds = 300;

/// Runs `ossa ARGS` through /bin/sh on the window system `screen`. The whole run
/// is bounded (kTimedOut after kRunSeconds): a window system that never answers
/// fails the test instead of hanging the suite.
RunResult runOssa(const std::string& args, const fs::path& dir, Screen screen) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = "timeout -k 5 " + std::to_string(kRunSeconds) + " " + screenPrefix(screen) + " " + quote(OSSA_EXE) + " " + args + " >" +
                          quote(out.string()) + " 2>" + quote(err.string()) + " </dev/null";
  const int raw = std::system(cmd.c_str());
  RunResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + (WIFSIGNALED(raw) ? WTERMSIG(raw) : 0);
  r.out = slurp(out);
  r.err = slurp(err);
  EXPECT_NE(r.status, kTimedOut) << "the run did not finish in " << kRunSeconds << " s\n" << r.err;
  EXPECT_NE(r.status, kXNotReady) << "the X server or window manager was not ready\n" << r.err;
  return r;
}

int lineCount(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

/// Asserts what tests/support/x-session.sh needs (scripts/setup.sh installs it all).
void requireXTools(bool wm) {
  ASSERT_EQ(std::system("command -v Xvfb >/dev/null 2>&1"), 0) << "Xvfb is missing (scripts/setup.sh installs xvfb)";
  if (!wm) return;
  ASSERT_EQ(std::system("command -v openbox xprop xev >/dev/null 2>&1"), 0)
      << "openbox or x11-utils is missing (scripts/setup.sh installs them)";
}

std::string model() { return std::string(OSSA_SOURCE_DIR) + "/assets/character.dae"; }

// Colours the viewer draws with (RenderSettings::clear_color, ImGui's dark WindowBg with alpha 0.94).
constexpr float kClear[3] = {0.08f, 0.09f, 0.11f};
constexpr float kWindowBg = 0.06f, kWindowAlpha = 0.94f;
// The HUD's rectangle (app/view_hud.hpp: kHudX, kHudY, kHudWidth).
constexpr int kHudX = 8, kHudY = 8, kHudW = 300;

int channelDiff(const std::uint8_t* p, const float rgb[3]) {
  int d = 0;
  for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(p[c]) - int(rgb[c] * 255.0f + 0.5f)));
  return d;
}

struct Shot {
  ossa::ImageData img;
  const std::uint8_t* at(int x, int y) const { return &img.rgba[(std::size_t(y) * img.width + x) * 4]; }
};

Shot load(const fs::path& p) {
  auto r = ossa::loadImage(p);
  EXPECT_TRUE(r) << p << ": " << (r ? "" : r.error().str());
  return Shot{r ? std::move(*r) : ossa::ImageData{}};
}

/// Pixels right of the HUD that are far from the clear colour: the character.
int characterPixels(const Shot& s) {
  int n = 0;
  for (int y = 0; y < s.img.height; ++y)
    for (int x = kHudX + kHudW + 4; x < s.img.width; ++x) n += channelDiff(s.at(x, y), kClear) > 40;
  return n;
}

/// Pixels of the HUD's left padding column that have ImGui's window background over the clear colour.
int hudBackgroundPixels(const Shot& s) {
  float bg[3];
  for (int c = 0; c < 3; ++c) bg[c] = kWindowBg * kWindowAlpha + kClear[c] * (1.0f - kWindowAlpha);
  int n = 0;
  const int x = kHudX + 4;  // inside the 8-pixel window padding: nothing but background there
  for (int y = kHudY + 24; y < std::min(s.img.height, kHudY + 200); ++y)
    n += channelDiff(s.at(x, y), bg) <= 3 && channelDiff(s.at(x, y), kClear) > 3;
  return n;
}

/// Pixels of ImGui's blue widgets (frames, buttons, title bar) inside the HUD rectangle.
int hudWidgetPixels(const Shot& s) {
  int n = 0;
  for (int y = kHudY; y < std::min(s.img.height, kHudY + 300); ++y)
    for (int x = kHudX; x < kHudX + kHudW; ++x) {
      const std::uint8_t* p = s.at(x, y);
      n += int(p[2]) - int(p[0]) > 35;
    }
  return n;
}

int differingPixels(const Shot& a, const Shot& b) {
  if (a.img.width != b.img.width || a.img.height != b.img.height) return a.img.width * a.img.height;
  int n = 0;
  for (int y = 0; y < a.img.height; ++y)
    for (int x = 0; x < a.img.width; ++x)
      for (int c = 0; c < 3; ++c)
        if (std::abs(int(a.at(x, y)[c]) - int(b.at(x, y)[c])) > 10) {
          ++n;
          break;
        }
  return n;
}

}  // namespace

TEST(ViewCli, MissingModelIsOneErrorLine) {
  const fs::path dir = outDir("missing");
  requireXTools(false);
  RunResult r = runOssa("view " + quote((dir / "no_such.dae").string()), dir, Screen::x);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err.rfind("ossa: error: ", 0), 0u) << r.err;
  EXPECT_EQ(lineCount(r.err), 1) << r.err;
}

TEST(ViewCli, BadScriptIsOneErrorLineNamingTheLine) {
  const fs::path dir = outDir("bad_script");
  std::ofstream(dir / "script.txt") << "0.5 key N\n1.0 key NO_SUCH_KEY\n";
  RunResult r = runOssa("view " + quote(model()) + " --script " + quote((dir / "script.txt").string()), dir, Screen::none);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err.rfind("ossa: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("script.txt:2:"), std::string::npos) << r.err;
  EXPECT_EQ(lineCount(r.err), 1) << r.err;
}

TEST(ViewCli, NoDisplayIsOneErrorLine) {
  const fs::path dir = outDir("no_display");
  RunResult r = runOssa("view " + quote(model()) + " --exit-after 1", dir, Screen::none);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "ossa: error: cannot open a window (no display?)\n");
}

TEST(ViewWindow, ScriptedSessionShowsCharacterHudAndClipChange) {
  requireXTools(false);
  if (!ossa::gpu::Gpu::available()) GTEST_SKIP() << "no Vulkan device";
  const fs::path dir = outDir("session");
  const fs::path shots = dir / "shots";
  std::ofstream(dir / "script.txt") << "# scripted session of view_test.cpp\n"
                                       "1.0 screenshot\n"
                                       "1.4 key N\n"
                                       "2.4 key F12\n"
                                       "2.6 key K\n"
                                       "2.8 resize 500 380\n"
                                       "3.1 resize 720 540\n"
                                       "3.4 resize 640 480\n"
                                       "3.7 minimize\n"
                                       "4.0 restore\n"
                                       "4.3 key SPACE\n"
                                       "4.4 key RIGHT\n"
                                       "4.5 char ?\n"
                                       "5.0 screenshot\n";
  RunResult r = runOssa("view " + quote(model()) + " --size 640x480 --script " + quote((dir / "script.txt").string()) +
                            " --exit-after 6 --screenshot-dir " + quote(shots.string()),
                        dir, Screen::x);
  ASSERT_EQ(r.status, 0) << "stderr:\n" << r.err << "stdout:\n" << r.out;
  EXPECT_EQ(r.err.find("ossa: error"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("ossa: clip '"), std::string::npos) << r.out;  // N changed the clip
  const fs::path a = shots / "ossa_screenshot_0000.png", b = shots / "ossa_screenshot_0001.png",
                 c = shots / "ossa_screenshot_0002.png";
  ASSERT_TRUE(fs::exists(a)) << r.out;
  ASSERT_TRUE(fs::exists(b)) << r.out;
  ASSERT_TRUE(fs::exists(c)) << r.out;
  EXPECT_NE(r.out.find(a.string()), std::string::npos) << r.out;  // the path is printed

  const Shot sa = load(a), sb = load(b), sc = load(c);
  ASSERT_EQ(sa.img.width, 640);
  ASSERT_EQ(sa.img.height, 480);
  EXPECT_EQ(sc.img.width, 640) << "the window came back to 640x480 after the resizes";
  EXPECT_EQ(sc.img.height, 480);
  for (const Shot* s : {&sa, &sb, &sc}) {
    std::printf("view_test: %dx%d character=%d hud_background=%d hud_widgets=%d\n", s->img.width, s->img.height,
                characterPixels(*s), hudBackgroundPixels(*s), hudWidgetPixels(*s));
    EXPECT_GT(characterPixels(*s), 2000) << "the character is drawn";
    EXPECT_GT(hudBackgroundPixels(*s), 60) << "the HUD window's background is at its corner";
    EXPECT_GT(hudWidgetPixels(*s), 800) << "the HUD's widgets are drawn";
  }
  std::printf("view_test: differing pixels %d\n", differingPixels(sa, sb));
  EXPECT_GT(differingPixels(sa, sb), 500) << "the clip change shows (pose and HUD text)";
}

// D switches the skinning method live (stdout says so) and the
// picture changes: the twisted arm, paused at 180 degrees of twist, loses its
// candy wrapper.
TEST(ViewWindow, DKeySwitchesToDualQuaternionSkinning) {
  requireXTools(false);
  if (!ossa::gpu::Gpu::available()) GTEST_SKIP() << "no Vulkan device";
  const fs::path dir = outDir("skinning");
  const fs::path shots = dir / "shots";
  const std::string arm = std::string(OSSA_SOURCE_DIR) + "/tests/data/twisted_arm.dae";
  std::ofstream(dir / "script.txt") << "1.3 key SPACE\n"  // paused in the clip's 180-degree hold (1..2 s)
                                       "1.8 screenshot\n"
                                       "2.2 key D\n"
                                       "2.8 screenshot\n";
  RunResult r = runOssa("view " + quote(arm) + " --size 480x480 --skinning linear --script " +
                            quote((dir / "script.txt").string()) + " --exit-after 3.5 --screenshot-dir " +
                            quote(shots.string()),
                        dir, Screen::x);
  ASSERT_EQ(r.status, 0) << "stderr:\n" << r.err << "stdout:\n" << r.out;
  EXPECT_NE(r.out.find("ossa: skinning dual-quaternion"), std::string::npos) << r.out;
  const fs::path a = shots / "ossa_screenshot_0000.png", b = shots / "ossa_screenshot_0001.png";
  ASSERT_TRUE(fs::exists(a) && fs::exists(b)) << r.out;
  const Shot sa = load(a), sb = load(b);
  std::printf("view_test: skinning switch changed %d pixels\n", differingPixels(sa, sb));
  EXPECT_GT(differingPixels(sa, sb), 300) << "the joint's shape and the HUD's method changed";
}

// On a CPU device the viewer draws 1 sample per pixel unless --msaa says otherwise, and says so.
TEST(ViewWindow, ACpuDeviceDefaultsToOneSampleAndAnExplicitMsaaWins) {
  requireXTools(false);
  if (!ossa::gpu::Gpu::available()) GTEST_SKIP() << "no Vulkan device";
  auto probe = ossa::gpu::Gpu::create({});
  ASSERT_TRUE(probe) << probe.error().str();
  const bool cpu = (*probe)->cpuDevice();
  probe->reset();
  const fs::path dir = outDir("cpu_msaa");
  const std::string sample = quote(std::string(OSSA_SOURCE_DIR) + "/assets/character.dae");
  const std::string line = "ossa: view: 1x MSAA, a CPU device's default";
  RunResult plain = runOssa("view " + sample + " --size 320x240 --exit-after 1", dir, Screen::x);
  ASSERT_EQ(plain.status, 0) << plain.err;
  EXPECT_EQ(plain.out.find(line) != std::string::npos, cpu) << plain.out;
  RunResult four = runOssa("view " + sample + " --size 320x240 --msaa 4 --exit-after 1", dir, Screen::x);
  ASSERT_EQ(four.status, 0) << four.err;
  EXPECT_EQ(four.out.find("a CPU device's default"), std::string::npos) << "--msaa wins: " << four.out;
}

// The viewer soak: 50 window resizes and a minimize/restore, then the
// viewer still draws the character at the final size.
TEST(ViewWindow, SurvivesFiftyResizesAndAMinimize) {
  requireXTools(false);
  if (!ossa::gpu::Gpu::available()) GTEST_SKIP() << "no Vulkan device";
  const fs::path dir = outDir("resize_soak");
  const fs::path shots = dir / "shots";
  fs::create_directories(shots);
  std::ofstream script(dir / "script.txt");
  double t = 0.5;
  for (int i = 0; i < 50; ++i, t += 0.08) {
    const int w = 320 + (i * 37) % 400, h = 240 + (i * 53) % 300;
    script << t << " resize " << w << " " << h << "\n";
  }
  script << t << " minimize\n" << t + 0.3 << " restore\n" << t + 0.6 << " resize 640 480\n"
         << t + 1.2 << " screenshot\n";
  script.close();
  RunResult r = runOssa("view " + quote(model()) + " --size 640x480 --script " + quote((dir / "script.txt").string()) +
                            " --exit-after " + std::to_string(t + 2.0) + " --screenshot-dir " + quote(shots.string()),
                        dir, Screen::x);
  ASSERT_EQ(r.status, 0) << "stderr:\n" << r.err << "stdout:\n" << r.out;
  EXPECT_EQ(r.err.find("ossa: error"), std::string::npos) << r.err;
  const fs::path a = shots / "ossa_screenshot_0000.png";
  ASSERT_TRUE(fs::exists(a)) << r.out;
  const Shot s = load(a);
  EXPECT_EQ(s.img.width, 640);
  EXPECT_EQ(s.img.height, 480);
  EXPECT_GT(characterPixels(s), 500) << "the character is still drawn after the resizes";
}

// The minimized path for real: Xvfb alone has no window manager, so
// glfwIconifyWindow would do nothing. This test runs on its own Xvfb with
// openbox, ready before the viewer starts (x-session.sh --wm: openbox has
// mapped a probe window), minimizes the viewer, checks that it stops drawing,
// restores it and checks that it draws the character again.
TEST(ViewWindow, MinimizedWindowStopsDrawingAndRestores) {
  requireXTools(true);
  if (!ossa::gpu::Gpu::available()) GTEST_SKIP() << "no Vulkan device";
  const fs::path dir = outDir("minimize");
  const fs::path shots = dir / "shots";
  fs::create_directories(shots);
  std::ofstream(dir / "script.txt") << "1.0 minimize\n"
                                       "2.0 restore\n"
                                       "3.0 screenshot\n";
  RunResult r = runOssa("-v view " + quote(model()) + " --size 640x480 --script " + quote((dir / "script.txt").string()) +
                            " --exit-after 4 --screenshot-dir " + quote(shots.string()),
                        dir, Screen::x_wm);
  ASSERT_EQ(r.status, 0) << "stderr:\n" << r.err << "stdout:\n" << r.out;
  EXPECT_EQ(r.err.find("ossa: error"), std::string::npos) << r.err;
  const std::size_t minimized = r.err.find("view: minimized, not drawing");
  const std::size_t restored = r.err.find("view: restored to 640x480");
  ASSERT_NE(minimized, std::string::npos) << "the window was never seen minimized\n" << r.err;
  ASSERT_NE(restored, std::string::npos) << "the window was never seen restored\n" << r.err;
  EXPECT_LT(minimized, restored);
  const fs::path a = shots / "ossa_screenshot_0000.png";
  ASSERT_TRUE(fs::exists(a)) << r.err;
  const Shot s = load(a);
  EXPECT_EQ(s.img.width, 640);
  EXPECT_EQ(s.img.height, 480);
  EXPECT_GT(characterPixels(s), 500) << "the character is drawn again after the restore";
}

// A window manager that takes the viewer's map request and never maps the
// window (one still starting up, or a stuck one). GLFW 3.3 would wait for the
// window's VisibilityNotify forever; the viewer gives up after its window-system
// deadline with one error line and exit status 1 (app/window_deadline.hpp).
TEST(ViewWindow, WindowManagerThatNeverMapsIsOneErrorLineNotAHang) {
  requireXTools(false);
  const fs::path dir = outDir("stuck_wm");
  RunResult r = runOssa("view " + quote(model()) + " --exit-after 60", dir, Screen::stuck_wm);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.err,
            "ossa: error: the window system did not answer within 20 s: creating and showing the window (is a window "
            "manager running and mapping windows?)\n");
}

/// Runs `x-session.sh [--wm] -- sh -c SCRIPT` with a fake `openbox` first on PATH
/// (the shell text `fake`) and kWait seconds for each wait.
constexpr int kWait = 5;
RunResult runXSession(const fs::path& dir, const std::string& fake, const std::string& script, bool wm = true) {
  const fs::path bin = dir / "bin";
  fs::create_directories(bin);
  std::ofstream(bin / "openbox") << "#!/bin/sh\n" << fake;
  fs::permissions(bin / "openbox", fs::perms::owner_all);
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = "PATH=" + quote(bin.string()) + ":\"$PATH\" OSSA_X_READY_SECONDS=" + std::to_string(kWait) + " timeout -k 5 120 " +
                          quote(OSSA_X_SESSION) + (wm ? " --wm" : "") + " -- sh -c " + quote(script) + " >" + quote(out.string()) +
                          " 2>" + quote(err.string()) + " </dev/null";
  const int raw = std::system(cmd.c_str());
  return RunResult{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out), slurp(err)};
}

// A window manager stuck in its first start-up (as openbox once was on a loaded
// CI machine): x-session.sh stops it and the X server, starts both afresh, and
// the command runs under the second start, the real openbox (the fake takes its
// own folder off PATH).
TEST(XSession, RestartsAWindowManagerStuckInItsFirstStart) {
  requireXTools(true);
  const fs::path dir = outDir("xsession_restart");
  const std::string marker = (dir / "started-once").string();
  const RunResult r = runXSession(dir,
                                  "if [ ! -e " + quote(marker) + " ]; then touch " + quote(marker) +
                                      "; echo 'stuck on purpose' >&2; exec sleep 600; fi\n"
                                      "PATH=${PATH#*:} exec openbox \"$@\"\n",
                                  "xprop -root _NET_SUPPORTING_WM_CHECK && echo ran");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("window id"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ran"), std::string::npos) << r.out;
  // On a loaded machine the real openbox may miss its first wait too: a third attempt is allowed.
  const std::string first = "x-session: attempt 1 of 3: the window manager (openbox) not ready after " +
                            std::to_string(kWait) + " s; its log: stuck on purpose \n";
  EXPECT_EQ(r.err.substr(0, first.size()), first) << r.err;
}

// Xvfb runs with -noreset (no window manager here, so each xprop is the only client): a
// client that connects and leaves does not reset the server
// (by default the last client's leaving does, which once broke openbox's connection when
// a readiness poll came first). A root property set by one client is seen by the next.
TEST(XSession, TheServerDoesNotResetWhenItsLastClientLeaves) {
  requireXTools(true);
  const fs::path dir = outDir("xsession_noreset");
  const RunResult r = runXSession(dir, "exit 1\n",
                                  "xprop -root -f OSSA_KEPT 8s -set OSSA_KEPT yes && sleep 0.2 && xprop -root OSSA_KEPT",
                                  /*wm=*/false);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "OSSA_KEPT(STRING) = \"yes\"\n") << r.err;
}

// A window manager that exits at once, every time: three attempts, each named
// with its log, then exit status 125; the command never runs.
TEST(XSession, GivesUpWithStatus125WhenTheWindowManagerKeepsExiting) {
  requireXTools(true);
  const fs::path dir = outDir("xsession_give_up");
  const RunResult r = runXSession(dir, "echo 'cannot start' >&2\nexit 3\n", "echo ran");
  EXPECT_EQ(r.status, kXNotReady) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err,
            "x-session: attempt 1 of 3: the window manager (openbox) exited; its log: cannot start \n"
            "x-session: attempt 2 of 3: the window manager (openbox) exited; its log: cannot start \n"
            "x-session: attempt 3 of 3: the window manager (openbox) exited; its log: cannot start \n"
            "x-session: the window system was not ready in 3 attempts\n");
}

namespace {

/// Waits up to 30 s for `p` to exist.
bool waitFor(const fs::path& p) {
  for (int i = 0; i < 300 && !fs::exists(p); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  return fs::exists(p);
}

/// Replaces `p` by `text` at once (a rename), with a newer modification time.
void replaceFile(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".new";
  std::ofstream(tmp, std::ios::binary) << text;
  std::error_code ec;
  fs::last_write_time(tmp, fs::last_write_time(p, ec) + std::chrono::seconds(2), ec);
  fs::rename(tmp, p);
}

}  // namespace

// --watch and a dropped file: a rewrite of the shown file is
// re-imported with the camera and the (paused) clip time kept, so the picture
// does not move; a broken rewrite keeps the last good model on screen and says
// why; a dropped model replaces the scene.
TEST(ViewWindow, WatchReloadsKeepsTheViewAndSurvivesABrokenRewrite) {
  requireXTools(false);
  if (!ossa::gpu::Gpu::available()) GTEST_SKIP() << "no Vulkan device";
  const fs::path dir = outDir("watch");
  const fs::path shots = dir / "shots", shown = dir / "model.dae";
  const std::string src = std::string(OSSA_SOURCE_DIR) + "/assets/";
  fs::copy_file(src + "character.dae", shown);
  fs::copy_file(src + "character.png", dir / "character.png");
  // Under ASan a re-import takes seconds: the script's times stretch so that each event
  // still comes after the one it waits for.
#if defined(__SANITIZE_ADDRESS__)
  constexpr double kStretch = 4.0;
#else
  constexpr double kStretch = 1.0;
#endif
  std::ofstream(dir / "script.txt") << 0.2 * kStretch << " key SPACE\n"
                                    << 1.0 * kStretch << " screenshot\n"
                                    << 2.5 * kStretch << " screenshot\n"
                                    << 4.0 * kStretch << " screenshot\n"
                                    << 4.3 * kStretch << " drop " << src << "character_polylist.dae\n";
  const std::string text = slurp(shown);
  std::thread writer([&] {
    if (!waitFor(shots / "ossa_screenshot_0000.png")) return;
    replaceFile(shown, text);  // the same model, newer: re-imported
    if (!waitFor(shots / "ossa_screenshot_0001.png")) return;
    replaceFile(shown, text.substr(0, text.size() / 2));  // broken
  });
  RunResult r = runOssa("view " + quote(shown.string()) + " --watch --size 640x480 --script " +
                            quote((dir / "script.txt").string()) + " --exit-after " + std::to_string(5.5 * kStretch) + " --screenshot-dir " + quote(shots.string()),
                        dir, Screen::x);
  writer.join();
  ASSERT_EQ(r.status, 0) << "stderr:\n" << r.err << "stdout:\n" << r.out;
  EXPECT_EQ(r.err.find("ossa: error"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("ossa: reloaded " + shown.string()), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("ossa: warning: re-import: " + shown.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the last good scene stays"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("ossa: dropped 1 model file(s)"), std::string::npos) << r.out;
  const Shot a = load(shots / "ossa_screenshot_0000.png"), b = load(shots / "ossa_screenshot_0001.png"),
             c = load(shots / "ossa_screenshot_0002.png");
  std::printf("view_test: watch: differing pixels before/after the reload %d, characters %d %d %d\n", differingPixels(a, b),
              characterPixels(a), characterPixels(b), characterPixels(c));
  EXPECT_GT(characterPixels(b), 2000) << "the reloaded model is drawn";
  EXPECT_LT(differingPixels(a, b), 400) << "camera and clip time kept (only the HUD's frame time changes)";
  EXPECT_GT(characterPixels(c), 2000) << "the last good model stays after the broken rewrite";
}
