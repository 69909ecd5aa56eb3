// Hostile and broken files and output safety, end to end:
// each case runs the built `ossa` program in a child process and checks what a
// user sees — exit status exactly 1 (never a signal), exactly one stderr line
// `ossa: error: FILE:LINE: ...` with the expected message — or, for files that
// must load with a warning, exit 0 and the warning. The files live in
// tests/hostile/ (regenerate with tests/hostile/make_hostile.py); the large or
// parametric ones (truncations, 100 000 nested nodes, 10 000 joints, a 1 MB
// array with an absurd count, unreadable files) are generated here into
// $OSSA_TEST_OUT.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
#include "support/flat_png.hpp"
#include "support/privileges.hpp"

namespace ossa::test {
namespace {

namespace fs = std::filesystem;

const fs::path kHostile = fs::path(OSSA_SOURCE_DIR) / "tests" / "hostile";

// Peak RSS allowed for one `ossa inspect` of a small broken file. The program
// alone maps ~130 MiB of shared libraries (OpenImageIO, Vulkan loader); under
// ASan (this test is built with the same flags as `ossa`) shadow memory and the
// quarantine add several hundred MiB.
#if defined(__SANITIZE_ADDRESS__)
constexpr long kRssBoundKb = 1024L * 1024;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr long kRssBoundKb = 1024L * 1024;
#else
constexpr long kRssBoundKb = 200L * 1024;
#endif
#else
constexpr long kRssBoundKb = 200L * 1024;
#endif

fs::path outBase() {
  const char* env = std::getenv("OSSA_TEST_OUT");
  fs::path base = env && *env ? fs::path(env) : fs::temp_directory_path() / "ossa-test-out";
  fs::create_directories(base);
  return base;
}

/// A fresh folder for the current test (emptied on each call).
fs::path outDir() {
  const fs::path base = outBase();
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string leaf = "hostile-" + std::to_string(getpid());
  if (info) {
    leaf += std::string("-") + info->test_suite_name() + "-" + info->name();
    std::replace(leaf.begin(), leaf.end(), '/', '_');
  }
  fs::path p = base / leaf;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string readFile(const fs::path& p, std::size_t limit = std::size_t(1) << 30) {
  std::ifstream in(p, std::ios::binary);
  std::error_code ec;
  const auto size = fs::file_size(p, ec);
  std::string s(ec ? 0 : std::min<std::size_t>(static_cast<std::size_t>(size), limit), '\0');
  in.read(s.data(), static_cast<std::streamsize>(s.size()));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

void writeFile(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary).write(text.data(), static_cast<std::streamsize>(text.size()));
}

/// 1-based line of the first occurrence of `marker` in `text` (0 if absent).
int lineOf(const std::string& text, const std::string& marker) {
  const auto pos = text.find(marker);
  if (pos == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

struct RunResult {
  bool exited = false;     ///< WIFEXITED
  int status = -1;         ///< WEXITSTATUS
  int signal = 0;          ///< WTERMSIG when killed by a signal
  bool timed_out = false;
  long max_rss_kb = 0;     ///< the child's peak resident set (wait4 rusage; Linux counts the
                           ///< test process's own RSS at fork in it, which is kept small)
  double seconds = 0;
  std::string out, err;

  std::string describe() const {
    std::ostringstream s;
    if (timed_out) s << "TIMED OUT; ";
    if (exited) s << "exit " << status;
    else s << "killed by signal " << signal << " (" << strsignal(signal) << ")";
    s << ", " << max_rss_kb / 1024 << " MiB peak, " << seconds << " s\n--- stderr ---\n"
      << err.substr(0, 4000) << "\n--- stdout ---\n" << out.substr(0, 2000);
    return s.str();
  }
};

/// Runs `ossa ARGS...` with stdout/stderr into files, killing it after `timeout_s`.
RunResult runOssa(const std::vector<std::string>& args, double timeout_s = 120.0, bool unprivileged = false) {
  const fs::path dir = outBase();
  static int serial = 0;
  const std::string stem = "run-" + std::to_string(getpid()) + "-" + std::to_string(serial++);
  const fs::path out_path = dir / (stem + ".out"), err_path = dir / (stem + ".err");
  std::vector<std::string> argv_s{OSSA_EXE};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);

  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    const int o = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = open("/dev/null", O_RDONLY);
    if (o < 0 || e < 0 || in < 0) _exit(125);
    dup2(in, 0);
    dup2(o, 1);
    dup2(e, 2);
    if (unprivileged && !test::execWithoutRootPrivileges()) _exit(124);
    execv(argv[0], argv.data());
    _exit(126);
  }
  RunResult r;
  if (pid < 0) {
    r.err = "fork failed";
    return r;
  }
  int wstatus = 0;
  rusage usage{};
  for (;;) {
    const pid_t w = wait4(pid, &wstatus, WNOHANG, &usage);
    if (w == pid) break;
    if (w < 0 && errno != EINTR) break;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed > timeout_s && !r.timed_out) {
      r.timed_out = true;
      kill(pid, SIGKILL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.exited = WIFEXITED(wstatus);
  r.status = r.exited ? WEXITSTATUS(wstatus) : -1;
  r.signal = WIFSIGNALED(wstatus) ? WTERMSIG(wstatus) : 0;
  r.max_rss_kb = usage.ru_maxrss;
  // At most 16 MiB of each stream is kept (a runaway output must not exhaust the test).
  r.out = readFile(out_path, std::size_t(16) << 20);
  r.err = readFile(err_path, std::size_t(16) << 20);
  fs::remove(out_path);
  fs::remove(err_path);
  return r;
}

/// The user-facing error contract: exit status exactly 1 by exit() (no signal,
/// no timeout), and stderr exactly one line "ossa: error: ..." naming `file`
/// (with ":LINE:" when line > 0) and containing `message`.
void expectCleanError(const RunResult& r, const std::string& file, int line, const std::string& message) {
  ASSERT_FALSE(r.timed_out) << r.describe();
  ASSERT_TRUE(r.exited) << r.describe();
  EXPECT_EQ(r.status, 1) << r.describe();
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr must be exactly one line\n" << r.describe();
  EXPECT_TRUE(r.err.ends_with('\n')) << r.describe();
  EXPECT_TRUE(r.err.starts_with("ossa: error: ")) << r.describe();
  if (!file.empty()) {
    const std::string where = line > 0 ? file + ":" + std::to_string(line) + ": " : file + ":";
    EXPECT_NE(r.err.find(where), std::string::npos) << "expected '" << where << "' in stderr\n" << r.describe();
  }
  EXPECT_NE(r.err.find(message), std::string::npos) << "expected '" << message << "' in stderr\n" << r.describe();
}

/// A file that must import (exit 0) with `warning` among the warnings.
void expectWarning(const RunResult& r, const std::string& warning) {
  ASSERT_FALSE(r.timed_out) << r.describe();
  ASSERT_TRUE(r.exited) << r.describe();
  EXPECT_EQ(r.status, 0) << r.describe();
  EXPECT_EQ(r.err.find("ossa: error"), std::string::npos) << r.describe();
  EXPECT_NE((r.out + r.err).find(warning), std::string::npos) << "expected warning '" << warning << "'\n" << r.describe();
}

// ---- image bombs (textures from untrusted uploads) ----------------

// Peak RSS allowed for `ossa inspect` of a model whose texture declares
// 16384x16384 pixels (1 GiB as RGBA8): the program's ~130 MiB plus the 4096x4096
// output (64 MiB) and a row.
constexpr long kBombRssBoundKb = kRssBoundKb + 100L * 1024;

/// `dir`/`name`, a flat PNG of `side`x`side`, unless an earlier run left it there.
fs::path bombPng(const fs::path& dir, const std::string& name, int side, test::PngKind kind, bool interlaced = false) {
  const fs::path p = dir / name;
  if (fs::exists(p)) return p;
  const fs::path tmp = dir / (name + ".tmp-" + std::to_string(getpid()));  // ctest runs tests in parallel
  EXPECT_TRUE(test::writeFlatPng(tmp, {side, side, kind, interlaced, 200, 100, 50, 255}));
  fs::rename(tmp, p);
  return p;
}

/// image_file_uri.dae with `count` textured materials, texture i being bomb<i>.png.
std::string bombModel(int count) {
  std::string text = readFile(kHostile / "image_file_uri.dae");
  std::string images, effects, materials;
  const std::string fx = text.substr(text.find("<effect id=\"fx\">"), text.find("</effect>") + 9 - text.find("<effect id=\"fx\">"));
  for (int i = 0; i < count; ++i) {
    const std::string n = std::to_string(i), tex = i == 0 ? "tex" : "tex" + n;
    images += "<image id=\"" + tex + "\" name=\"" + tex + "\"><init_from>bomb" + n + ".png</init_from></image>\n";
    if (i == 0) continue;
    std::string e = fx;
    e.replace(e.find("id=\"fx\""), 7, "id=\"fx" + n + "\"");
    e.replace(e.find("<init_from>tex<"), 15, "<init_from>" + tex + "<");
    effects += e + "\n";
    materials += "<material id=\"mat" + n + "\" name=\"mat" + n + "\"><instance_effect url=\"#fx" + n + "\"/></material>\n";
  }
  const std::string old_image = "<image id=\"tex\" name=\"tex\"><init_from>file:///etc/passwd</init_from></image>\n";
  text.replace(text.find(old_image), old_image.size(), images);
  text.replace(text.find("</library_effects>"), 0, effects);
  text.replace(text.find("</library_materials>"), 0, materials);
  return text;
}

TEST(ImageBomb, InspectDownscalesWhileDecoding) {
  const fs::path dir = outBase() / "image-bomb-16384";
  fs::create_directories(dir);
  const fs::path png = bombPng(dir, "bomb0.png", 16384, test::PngKind::rgb8);
  ASSERT_LT(fs::file_size(png), 2u << 20) << "the bomb is meant to be a small file";
  writeFile(dir / "inspect.dae", bombModel(1));
  RunResult r = runOssa({"inspect", "--json", (dir / "inspect.dae").string()});
  expectWarning(r, "is 16384x16384, downscaled to 4096x4096");
  EXPECT_LT(r.max_rss_kb, kBombRssBoundKb) << r.describe();
  std::printf("[ image bomb ] inspect of a 16384x16384 PNG: %ld MiB peak, %.1f s\n", r.max_rss_kb / 1024, r.seconds);
  const auto at = r.out.find("\"decoded_bytes\": ");
  ASSERT_NE(at, std::string::npos) << r.out;
  EXPECT_EQ(std::stoull(r.out.substr(at + 17)), 4096ull * 4096 * 4);
  EXPECT_NE(r.out.find("\"file_bytes\": " + std::to_string(fs::file_size(png))), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"source_width\": 16384"), std::string::npos) << r.out;
}

// Adam7 cannot be reassembled row by row: the filter samples pass 7, and the
// other passes are read into the same one-row buffer.
TEST(ImageBomb, InterlacedInspectStaysSmall) {
  const fs::path dir = outBase() / "image-bomb-16384-adam7";
  fs::create_directories(dir);
  bombPng(dir, "bomb0.png", 16384, test::PngKind::palette, true);
  writeFile(dir / "inspect.dae", bombModel(1));
  RunResult r = runOssa({"inspect", (dir / "inspect.dae").string()});
  expectWarning(r, "is 16384x16384, downscaled to 4096x4096");
  std::printf("[ image bomb ] inspect of an interlaced 16384x16384 PNG: %ld MiB peak, %.1f s\n", r.max_rss_kb / 1024,
              r.seconds);
  EXPECT_LT(r.max_rss_kb, kBombRssBoundKb) << r.describe();
}

// `ossa render` of the same bomb peaked at 3.1 GiB before textures were bounded;
// now the 64 MiB texture is uploaded once (plus mips and the driver's copy).
TEST(ImageBomb, RenderStaysBounded) {
  const fs::path dir = outBase() / "image-bomb-16384";
  fs::create_directories(dir);
  bombPng(dir, "bomb0.png", 16384, test::PngKind::rgb8);
  writeFile(dir / "render.dae", bombModel(1));
  const fs::path out = outDir() / "frames";
  RunResult r = runOssa({"render", (dir / "render.dae").string(), "--out", out.string(), "--frames", "1", "--size", "64x64"});
  expectWarning(r, "downscaled to 4096x4096");
  std::printf("[ image bomb ] render of a 16384x16384 PNG: %ld MiB peak, %.1f s\n", r.max_rss_kb / 1024, r.seconds);
  EXPECT_LT(r.max_rss_kb, kBombRssBoundKb + 300L * 1024) << r.describe();
  EXPECT_TRUE(fs::exists(out / "frame_0000.png"));
}

TEST(ImageBomb, MaxTextureSizeFlag) {
  const fs::path dir = outBase() / "image-bomb-16384";
  fs::create_directories(dir);
  bombPng(dir, "bomb0.png", 16384, test::PngKind::rgb8);
  writeFile(dir / "flag.dae", bombModel(1));
  RunResult r = runOssa({"inspect", "--max-texture-size", "256", (dir / "flag.dae").string()});
  expectWarning(r, "downscaled to 256x256");
}

TEST(ImageBomb, TenBombsStayUnderTheBudget) {
  const fs::path dir = outBase() / "image-bomb-ten";
  fs::create_directories(dir);
  for (int i = 0; i < 10; ++i) bombPng(dir, "bomb" + std::to_string(i) + ".png", 8192, test::PngKind::palette);
  writeFile(dir / "model.dae", bombModel(10));
  RunResult r = runOssa({"inspect", "--json", "--max-texture-memory", "128", (dir / "model.dae").string()});
  expectWarning(r, "would pass the budget of 128 MiB");
  std::printf("[ image bomb ] inspect of ten 8192x8192 PNGs, budget 128 MiB: %ld MiB peak, %.1f s\n", r.max_rss_kb / 1024,
              r.seconds);
  EXPECT_LT(r.max_rss_kb, kBombRssBoundKb + 128L * 1024) << r.describe();
  std::uint64_t decoded = 0;
  int found = 0;
  for (auto at = r.out.find("\"decoded_bytes\": "); at != std::string::npos; at = r.out.find("\"decoded_bytes\": ", at + 1)) {
    const std::uint64_t bytes = std::stoull(r.out.substr(at + 17));
    decoded += bytes;
    found += bytes > 0 ? 1 : 0;
  }
  EXPECT_LE(decoded, 128ull << 20);
  EXPECT_EQ(found, 2) << r.out;
}

// ---- the table of files in tests/hostile/ ------------------------------------

struct Case {
  const char* file;
  int exit;             ///< 1: an error; 0: imports with `message` as a warning
  const char* message;  ///< substring of the error line (or of a warning)
  const char* marker;   ///< the error's line is the first line holding this text ("" = no line)
};

/// How gtest (and so ctest's test list) shows a case: its file, not its bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.file; }

// clang-format off
const Case kCases[] = {
  // not COLLADA / not XML
  {"empty.dae",                     1, "empty", ""},
  {"garbage.dae",                   1, "malformed XML", ""},
  {"not_collada.dae",               1, "not a COLLADA document", "<svg"},
  {"utf16_bom.dae",                 1, "malformed XML", ""},
  {"nul_bytes.dae",                 1, "malformed XML", ""},
  {"malformed_tag.dae",             1, "malformed XML", "</vcountt>"},
  {"unclosed_root.dae",             1, "malformed XML", ""},
  // counts
  {"float_count_mismatch.dae",      1, "count=12 but the element holds 11 values", "<float_array id=\"quad-pos-array\""},
  {"float_count_huge.dae",          1, "count=99999999999 is larger than the file can describe", "<float_array id=\"quad-pos-array\""},
  {"float_count_negative.dae",      1, "count=-12 is negative", "<float_array id=\"quad-pos-array\""},
  {"accessor_count_huge.dae",       1, "count=99999999999 is larger than the file can describe", "<accessor source=\"#quad-pos-array\""},
  {"accessor_past_array.dae",       1, "reads past the end of its array of 12 values", "<accessor source=\"#quad-pos-array\""},
  {"accessor_stride_zero.dae",      1, "stride=0", "<accessor source=\"#quad-pos-array\""},
  {"accessor_offset_past.dae",      1, "reads past the end of its array of 12 values", "<accessor source=\"#quad-pos-array\""},
  {"name_count_mismatch.dae",       1, "count=3 but the element holds 2 names", "<Name_array"},
  {"vertex_weights_count_huge.dae", 1, "count=99999999999 is larger than the file can describe", "<vertex_weights"},
  {"vertex_weights_count_wrong.dae",1, "count=3 but the element holds 4 values", "<vcount>1 1 2 1"},
  {"ibm_count_short.dae",           1, "reads past the end of its array of 32 values", "<accessor source=\"#skin-ibm-array\""},
  {"bind_shape_short.dae",          1, "15", "<bind_shape_matrix>"},
  {"anim_key_count_mismatch.dae",   1, "2 INPUT times but 1 OUTPUT values", "<sampler id=\"anim-s\""},
  // indices
  {"p_index_out_of_range.dae",      1, "index 7 of the POSITION input is out of range", "<p>"},
  {"p_index_negative.dae",          1, "index -2 of the POSITION input is out of range", "<p>"},
  {"p_index_huge.dae",              1, "index 4294967296 of the POSITION input is out of range", "<p>"},
  {"p_texcoord_out_of_range.dae",   1, "index 9 of the TEXCOORD input is out of range", "<p>"},
  {"p_not_a_number.dae",            1, "not a valid integer number: 'x'", "<p>"},
  {"vcount_sum_too_big.dae",        1, "<vcount> sums to 5 vertices (10 indices) but <p> holds 8 indices", "<p>"},
  {"vcount_sum_too_small.dae",      1, "<vcount> sums to 3 vertices (6 indices) but <p> holds 8 indices", "<p>"},
  {"vcount_negative.dae",           1, "negative vertex count -4", "<vcount>-4"},
  {"vcount_huge.dae",               1, "but <p> holds 8 indices", "<p>"},
  {"v_joint_out_of_range.dae",      1, "joint index 5 in <v> is out of range (the skin has 2 joints)", "<v>"},
  {"v_weight_negative_index.dae",   1, "weight index -1 in <v> is out of range", "<v>"},
  {"v_vcount_sum_mismatch.dae",     1, "<vcount> sums to 6 influences (12 indices) but <v> holds 10 indices", "<v>"},
  // numbers
  {"nan_position.dae",              1, "NaN or infinite number 'nan'", "<float_array id=\"quad-pos-array\""},
  {"inf_position.dae",              1, "NaN or infinite number 'inf'", "<float_array id=\"quad-pos-array\""},
  {"overflow_position.dae",         1, "NaN or infinite number '1e999'", "<float_array id=\"quad-pos-array\""},
  {"nan_bind_shape.dae",            1, "NaN or infinite number 'NaN'", "<bind_shape_matrix>"},
  {"inf_key_time.dae",              1, "NaN or infinite number 'INF'", "<float_array id=\"anim-in-array\""},
  {"nan_translate.dae",             1, "NaN or infinite number 'nan'", "0 nan 0"},
  // references
  {"dangling_input_source.dae",     1, "'#no-such-source' names no element in the file", "#no-such-source"},
  {"dangling_instance_geometry.dae",1, "'#no-such-geometry' names no element in the file", "#no-such-geometry"},
  {"dangling_skin_source.dae",      1, "'#no-such-geometry' names no element in the file", "#no-such-geometry"},
  {"dangling_instance_node.dae",    1, "'#no-such-node' names no element in the file", "#no-such-node"},
  {"external_reference.dae",        1, "external document 'other.dae' not found", "other.dae#quad"},
  {"external_outside_folder.dae",   1, "external document '../valid.dae' leaves the model's folder and is refused", "../valid.dae#quad"},
  {"external_self_reference.dae",   1, "(a cycle)", "external_self_reference.dae#libnode"},
  {"instance_controller_wrong_kind.dae", 1, "instance_controller refers to a <geometry>", "<instance_controller"},
  {"unknown_joint.dae",             1, "skin joint 'J9' names no node", "<joints>"},
  {"instance_node_self.dae",        1, "(a cycle)", "<instance_node url=\"#libnode\""},
  {"instance_node_cycle.dae",       1, "(a cycle)", "<instance_node url=\"#libnode\""},
  {"instance_node_into_scene_cycle.dae", 1, "(a cycle)", "<instance_node url=\"#static\""},
  // DOCTYPE tricks: refused, nothing read through them
  {"doctype_external_entity.dae",   1, "DOCTYPE with ENTITY declarations is not supported", "<!ENTITY"},
  {"doctype_billion_laughs.dae",    1, "DOCTYPE with ENTITY declarations is not supported", "<!ENTITY"},
  {"doctype_parameter_entity.dae",  1, "DOCTYPE with ENTITY declarations is not supported", "<!ENTITY"},
  {"entity_reference_undeclared.dae", 0, "file '&xxe;' not found", ""},
  // loads, with a warning
  {"weights_all_zero.dae",          0, "4 vertices have no joint weight", ""},
  {"image_parent_escape.dae",       0, "'../../etc/passwd' leaves the model's folder and is refused", ""},
  {"image_absolute.dae",            0, "'/etc/passwd' is absolute and is refused", ""},
  {"image_file_uri.dae",            0, "'file:///etc/passwd' is absolute and is refused", ""},
  {"image_percent_escape.dae",      0, "leaves the model's folder and is refused", ""},
  {"image_backslash_escape.dae",    0, "leaves the model's folder and is refused", ""},
  {"image_huge_png.dae",            0, "60000x60000", ""},
  {"material_nan_shininess.dae",    0, "material 'mat': <shininess>: NaN or infinite number 'nan'; 32 is used", ""},
  {"material_huge_shininess.dae",   0, "<shininess> 1e+38 is above the largest exponent; 4096 is used", ""},
  {"material_negative_emission.dae",0, "<emission> has components outside 0..65504; they are clamped", ""},
  {"material_transparency_inf.dae", 0, "<transparency>: NaN or infinite number 'inf'; 1 is used", ""},
  {"material_opaque_unknown.dae",   0, "opaque=\"EVERYTHING\" is not A_ONE, RGB_ZERO, A_ZERO or RGB_ONE", ""},
  {"valid.dae",                     0, "", ""},
};
// clang-format on

class HostileFile : public ::testing::TestWithParam<Case> {};

TEST_P(HostileFile, InspectGivesOneClearLineOrAWarning) {
  const Case& c = GetParam();
  const fs::path file = kHostile / c.file;
  ASSERT_TRUE(fs::exists(file)) << file << " (run tests/hostile/make_hostile.py)";
  const std::string text = readFile(file);
  const RunResult r = runOssa({"inspect", file.string()});
  // Whatever the outcome, nothing of /etc/passwd may show (no entity, no image read).
  EXPECT_EQ((r.out + r.err).find("root:x:0:0"), std::string::npos) << r.describe();
  // A broken 5 KiB file never needs much memory.
  EXPECT_LT(r.max_rss_kb, kRssBoundKb) << r.describe();
  if (c.exit == 0) {
    expectWarning(r, c.message);
    if (std::string(c.file) == "valid.dae") {
      EXPECT_NE(r.out.find("warnings: 0"), std::string::npos) << r.describe();
    }
    return;
  }
  int line = 0;
  const std::string marker = c.marker;
  if (!marker.empty()) {
    line = lineOf(text, marker);
    ASSERT_GT(line, 0) << "marker not in " << c.file << ": " << marker;
  }
  expectCleanError(r, file.string(), line, c.message);
  if (line == 0 && marker.empty() && text.size() > 0 && std::string(c.file) != "utf16_bom.dae") {
    // Malformed XML without a fixed marker: the line must still be given and lie inside the file.
    const std::string prefix = "ossa: error: " + file.string() + ":";
    ASSERT_TRUE(r.err.starts_with(prefix)) << r.describe();
    const int got = std::atoi(r.err.c_str() + prefix.size());
    EXPECT_GE(got, 1) << r.describe();
    EXPECT_LE(got, 1 + static_cast<int>(std::count(text.begin(), text.end(), '\n'))) << r.describe();
  }
}

std::string caseName(const ::testing::TestParamInfo<Case>& info) {
  std::string s = info.param.file;
  s = s.substr(0, s.find('.'));
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(Files, HostileFile, ::testing::ValuesIn(kCases), caseName);

TEST(Hostile, EveryFileInTheFolderHasACase) {
  std::set<std::string> listed;
  for (const Case& c : kCases) listed.insert(c.file);
  std::size_t dae = 0;
  for (const auto& e : fs::directory_iterator(kHostile)) {
    if (e.path().extension() != ".dae") continue;
    ++dae;
    EXPECT_TRUE(listed.count(e.path().filename().string())) << e.path() << " has no entry in kCases";
  }
  EXPECT_GE(dae, 40u);
}

// Two documents that reference each other: one line, in the second, naming the chain.
TEST(Hostile, ExternalReferenceLoopNamesTheChain) {
  const fs::path a = kHostile / "external_loop" / "a.dae";
  const RunResult r = runOssa({"inspect", a.string()});
  expectCleanError(r, (kHostile / "external_loop" / "b.dae").string(), 0,
                   "external references form a loop: a.dae -> b.dae -> a.dae");
}

// ---- generated cases ----------------------------------------------------------

std::string validText() { return readFile(kHostile / "valid.dae"); }

/// valid.dae cut at ~20 offsets spread over the whole document (plus a few
/// chosen ones: inside the prolog, inside a number, inside an attribute).
TEST(Hostile, TruncatedAtManyOffsets) {
  const std::string text = validText();
  const std::size_t end = text.rfind("</COLLADA>");
  ASSERT_NE(end, std::string::npos);
  std::vector<std::size_t> offsets{1, 5, 21, text.find("<COLLADA") + 4, text.find("count=\"12\"") + 8,
                                   text.find("0 0 0 1 0 0") + 7, text.find("<vcount>") + 3, end - 1, end + 5};
  for (std::size_t i = 1; offsets.size() < 24; ++i) offsets.push_back(end * i / 16);
  const fs::path dir = outDir();
  for (std::size_t off : offsets) {
    SCOPED_TRACE("truncated at byte " + std::to_string(off));
    const fs::path f = dir / ("truncated_" + std::to_string(off) + ".dae");
    const std::string cut = text.substr(0, off);
    writeFile(f, cut);
    const RunResult r = runOssa({"inspect", f.string()});
    expectCleanError(r, f.string(), 0, "malformed XML");
    // The line is where the text stops (or the line before, when it ends in a line break).
    const std::string prefix = "ossa: error: " + f.string() + ":";
    const int last = 1 + static_cast<int>(std::count(cut.begin(), cut.end(), '\n'));
    const int got = r.err.starts_with(prefix) ? std::atoi(r.err.c_str() + prefix.size()) : 0;
    EXPECT_GE(got, 1) << r.describe();
    EXPECT_LE(got, last) << r.describe();
  }
}

TEST(Hostile, BinaryGarbageOfManyKinds) {
  const fs::path dir = outDir();
  std::string zeros(8192, '\0'), random(65536, '\0'), angle(100000, '<');
  unsigned x = 12345;
  for (char& ch : random) {
    x = x * 1103515245u + 12345u;
    ch = static_cast<char>(x >> 16);
  }
  const std::string png = readFile(kHostile / "huge.png");
  int k = 0;
  for (const std::string& bytes : {zeros, random, angle, png, std::string("<COLLADA")}) {
    const fs::path f = dir / ("garbage_" + std::to_string(k++) + ".dae");
    writeFile(f, bytes);
    const RunResult r = runOssa({"inspect", f.string()});
    expectCleanError(r, f.string(), 0, "");
  }
}

TEST(Hostile, Directory) {
  const fs::path dir = outDir() / "model.dae";
  fs::create_directories(dir);
  const RunResult r = runOssa({"inspect", dir.string()});
  expectCleanError(r, dir.string(), 0, "directory");
}

TEST(Hostile, MissingFile) {
  const fs::path f = outDir() / "no_such_model.dae";
  const RunResult r = runOssa({"inspect", f.string()});
  expectCleanError(r, f.string(), 0, "no such file");
}

TEST(Hostile, UnreadablePermissions) {
  const fs::path f = outDir() / "unreadable.dae";
  writeFile(f, validText());
  fs::permissions(f, fs::perms::none);
  // As root too: the child runs ossa without root's capabilities.
  const RunResult r = runOssa({"inspect", f.string()}, 120.0, /*unprivileged=*/true);
  fs::permissions(f, fs::perms::owner_all);
  expectCleanError(r, f.string(), 0, "cannot be opened");
}

/// count="99999999999" on an array of a 1 MB file: no allocation beyond what the
/// file can describe. Peak memory is compared with the same file's valid twin.
TEST(Hostile, AbsurdCountDoesNotAllocate) {
  const fs::path dir = outDir();
  std::string floats;
  for (int i = 0; i < 250000; ++i) floats += "0 1 ";
  const std::string text = validText();
  const std::string from = "count=\"12\">0 0 0 1 0 0 1 1 0 0 1 0<";
  ASSERT_NE(text.find(from), std::string::npos);
  std::string twin = text, huge = text;
  twin.replace(twin.find(from), from.size(), "count=\"500012\">0 0 0 1 0 0 1 1 0 0 1 0 " + floats + "<");
  huge.replace(huge.find(from), from.size(), "count=\"99999999999\">0 0 0 1 0 0 1 1 0 0 1 0 " + floats + "<");
  const fs::path ft = dir / "twin.dae", fh = dir / "huge_count.dae";
  writeFile(ft, twin);
  writeFile(fh, huge);
  const RunResult base = runOssa({"inspect", ft.string()});
  ASSERT_TRUE(base.exited && base.status == 0) << base.describe();
  const RunResult r = runOssa({"inspect", fh.string()});
  expectCleanError(r, fh.string(), lineOf(huge, "<float_array id=\"quad-pos-array\""), "larger than the file can describe");
  const long limit_kb = base.max_rss_kb + static_cast<long>(20 * huge.size() / 1024);
  EXPECT_LT(r.max_rss_kb, limit_kb) << "peak " << r.max_rss_kb << " KiB vs valid twin " << base.max_rss_kb << " KiB";
  EXPECT_LT(r.max_rss_kb, kRssBoundKb) << r.describe();
}

/// 100 000 nested <node>s: no stack overflow; a clear error or a load. (--json:
/// the human listing indents each node by its depth, O(depth²) output.)
TEST(Hostile, HundredThousandNestedNodes) {
  const int depth = 100000;
  std::string text = "<?xml version=\"1.0\"?>\n<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
                     "<library_visual_scenes><visual_scene id=\"s\">\n";
  for (int i = 0; i < depth; ++i) text += "<node id=\"n" + std::to_string(i) + "\"><translate>0 0.001 0</translate>\n";
  for (int i = 0; i < depth; ++i) text += "</node>";
  text += "\n</visual_scene></library_visual_scenes><scene><instance_visual_scene url=\"#s\"/></scene></COLLADA>\n";
  const fs::path f = outDir() / "deep.dae";
  writeFile(f, text);
  const RunResult r = runOssa({"inspect", "--json", f.string()}, 300.0);
  ASSERT_FALSE(r.timed_out) << r.describe();
  ASSERT_TRUE(r.exited) << "no stack overflow\n" << r.describe();
  if (r.status != 0) expectCleanError(r, f.string(), 0, "");
}

/// A skin with 10 000 joints (a chain of nodes): loads, or a clear error; bounded time.
TEST(Hostile, TenThousandJoints) {
  const int n = 10000;
  std::string names, ibm, nodes, close;
  for (int i = 0; i < n; ++i) {
    names += "J" + std::to_string(i) + " ";
    ibm += "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 ";
    nodes += "<node id=\"j" + std::to_string(i) + "\" sid=\"J" + std::to_string(i) + "\" type=\"JOINT\"><translate>0 0.01 0</translate>\n";
    close += "</node>";
  }
  std::string text = validText();
  auto replace = [&](const std::string& from, const std::string& to) {
    const auto p = text.find(from);
    ASSERT_NE(p, std::string::npos) << from;
    text.replace(p, from.size(), to);
  };
  replace("<Name_array id=\"skin-joints-array\" count=\"2\">J0 J1</Name_array>",
          "<Name_array id=\"skin-joints-array\" count=\"" + std::to_string(n) + "\">" + names + "</Name_array>");
  replace("<accessor source=\"#skin-joints-array\" count=\"2\"", "<accessor source=\"#skin-joints-array\" count=\"" + std::to_string(n) + "\"");
  const std::string ibm_from = text.substr(text.find("<float_array id=\"skin-ibm-array\""),
                                           text.find("</float_array>", text.find("skin-ibm-array")) - text.find("<float_array id=\"skin-ibm-array\""));
  replace(ibm_from, "<float_array id=\"skin-ibm-array\" count=\"" + std::to_string(16 * n) + "\">" + ibm);
  replace("<accessor source=\"#skin-ibm-array\" count=\"2\"", "<accessor source=\"#skin-ibm-array\" count=\"" + std::to_string(n) + "\"");
  // vertex i bound to joint 9999 - i: indices across the whole range.
  replace("<v>0 0 0 0 0 1 1 1 1 0</v>", "<v>9999 0 9998 0 9997 1 0 1 5000 0</v>");
  const std::string scene_from = text.substr(text.find("<node id=\"j0\""), text.find("<node id=\"mesh\"") - text.find("<node id=\"j0\""));
  replace(scene_from, nodes + close + "\n</node>\n");
  replace("<skeleton>#j0</skeleton>", "<skeleton>#arm</skeleton>");
  replace("target=\"j1/rz.ANGLE\"", "target=\"j1/t.Y\"");
  const fs::path f = outDir() / "joints10k.dae";
  writeFile(f, text);
  const RunResult r = runOssa({"inspect", "--json", f.string()}, 120.0);
  ASSERT_FALSE(r.timed_out) << r.describe();
  ASSERT_TRUE(r.exited) << r.describe();
  if (r.status == 0) {
    EXPECT_NE(r.out.find("\"joints\": 10000"), std::string::npos) << r.out.substr(0, 400);
  } else {
    expectCleanError(r, f.string(), 0, "");
  }
}

/// 20 000 sibling library nodes all instanced from the scene (breadth, and a
/// large instance_node fan-out); no quadratic blow-up beyond the timeout.
TEST(Hostile, ManyInstanceNodes) {
  std::string text = validText();
  std::string lib, inst;
  for (int i = 0; i < 20000; ++i) {
    lib += "<node id=\"L" + std::to_string(i) + "\"/>\n";
    inst += "<instance_node url=\"#L" + std::to_string(i) + "\"/>";
  }
  text.replace(text.find("</library_nodes>"), 0, lib);
  text.replace(text.find("<instance_node url=\"#libnode\"/>"), 0, inst);
  const fs::path f = outDir() / "fanout.dae";
  writeFile(f, text);
  const RunResult r = runOssa({"inspect", f.string()}, 120.0);
  ASSERT_FALSE(r.timed_out) << r.describe();
  ASSERT_TRUE(r.exited) << r.describe();
  if (r.status != 0) expectCleanError(r, f.string(), 0, "");
}

// ---- output safety ---------------------------------------------

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> s;
  for (const auto& e : fs::recursive_directory_iterator(dir)) s.insert(fs::relative(e.path(), dir).string());
  return s;
}

TEST(OutputSafety, PoseOutIsADirectory) {
  const fs::path dir = outDir();
  const fs::path target = dir / "pose.json";
  fs::create_directories(target / "inside");
  const auto before = listing(dir);
  const RunResult r = runOssa({"pose", (kHostile / "valid.dae").string(), "--time", "0.5", "--out", target.string()});
  expectCleanError(r, "", 0, "pose.json");
  EXPECT_TRUE(fs::is_directory(target));
  EXPECT_EQ(listing(dir), before) << "no temporary or partial file may be left behind";
}

TEST(OutputSafety, PoseBrokenModelLeavesExistingFileUntouched) {
  const fs::path dir = outDir();
  const fs::path target = dir / "pose.json";
  writeFile(target, "previous contents\n");
  const auto before = listing(dir);
  const RunResult r = runOssa({"pose", (kHostile / "p_index_out_of_range.dae").string(), "--time", "0", "--out", target.string()});
  expectCleanError(r, (kHostile / "p_index_out_of_range.dae").string(), 0, "out of range");
  EXPECT_EQ(readFile(target), "previous contents\n");
  EXPECT_EQ(listing(dir), before);
}

TEST(OutputSafety, PoseIntoMissingFolder) {
  const fs::path dir = outDir();
  const fs::path target = dir / "no" / "such" / "pose.json";
  const RunResult r = runOssa({"pose", (kHostile / "valid.dae").string(), "--time", "0", "--out", target.string()});
  expectCleanError(r, "", 0, "pose.json");
  EXPECT_FALSE(fs::exists(dir / "no"));
}

TEST(OutputSafety, PoseWritesCompleteFile) {
  const fs::path dir = outDir();
  const fs::path target = dir / "pose.json";
  writeFile(target, "old");
  const RunResult r = runOssa({"pose", (kHostile / "valid.dae").string(), "--time", "0.5", "--out", target.string()});
  ASSERT_TRUE(r.exited && r.status == 0) << r.describe();
  const std::string json = readFile(target);
  EXPECT_TRUE(json.starts_with("{")) << json.substr(0, 100);
  EXPECT_TRUE(json.ends_with("}\n")) << "complete JSON";
  EXPECT_EQ(listing(dir), std::set<std::string>{"pose.json"});
}

TEST(OutputSafety, RenderOutIsAnExistingFile) {
  const fs::path dir = outDir();
  const fs::path target = dir / "frames";
  writeFile(target, "not a folder");
  const RunResult r = runOssa({"render", (kHostile / "valid.dae").string(), "--out", target.string(), "--frames", "1", "--size", "16x16"});
  expectCleanError(r, "", 0, "not a folder");
  EXPECT_EQ(readFile(target), "not a folder");
  EXPECT_EQ(listing(dir), std::set<std::string>{"frames"});
}

TEST(OutputSafety, RenderFramePathIsADirectory) {
  const fs::path dir = outDir();
  const fs::path out = dir / "frames";
  fs::create_directories(out / "frame_0000.png");
  const auto before = listing(dir);
  const RunResult r = runOssa({"render", (kHostile / "valid.dae").string(), "--out", out.string(), "--frames", "1", "--size", "16x16"}, 300.0);
  expectCleanError(r, "", 0, "frame_0000.png");
  EXPECT_TRUE(fs::is_directory(out / "frame_0000.png"));
  EXPECT_EQ(listing(dir), before) << "no temporary or partial file may be left behind";
}

TEST(OutputSafety, RenderBrokenModelCreatesNothing) {
  const fs::path dir = outDir();
  const fs::path out = dir / "frames";
  const RunResult r = runOssa({"render", (kHostile / "nan_position.dae").string(), "--out", out.string(), "--frames", "1", "--size", "16x16"}, 300.0);
  expectCleanError(r, (kHostile / "nan_position.dae").string(), 0, "NaN");
  EXPECT_FALSE(fs::exists(out)) << "a failed render must not leave an output folder";
}

}  // namespace
}  // namespace ossa::test
