// --environment, --background, --tonemap and --exposure through the program: an .hdr
// file written here (Radiance RGBE, flat scanlines) lights the frame and shows behind it;
// bad files are one clear error line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "ossa/assets/image_io.hpp"
#include "ossa/gpu/gpu.hpp"
#include "support/cli_run.hpp"

namespace ossa {
namespace {

namespace fs = std::filesystem;
using test::expectOneErrorLine;
using test::kExe;
using test::kSample;
using test::run;
using test::scratch;

/// A w x h Radiance .hdr of uniform radiance 2^(e - 128) x 128.5 / 256 (e = 129: 1.004).
fs::path writeHdr(const fs::path& p, int w, int h, unsigned char e = 129) {
  std::ofstream out(p, std::ios::binary);
  out << "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y " << h << " +X " << w << "\n";
  for (int i = 0; i < w * h; ++i) out.put(char(128)).put(char(128)).put(char(128)).put(char(e));
  return p;
}

TEST(CliEnvironment, BadEnvironmentFilesAreOneErrorLine) {
  const fs::path dir = scratch("environment_bad");
  expectOneErrorLine(run({kExe, "render", kSample, "--out", dir.string(), "--environment", "/nonexistent/sky.hdr"}),
                     "--environment");
  const fs::path wide = writeHdr(dir / "wide.hdr", 12, 2);
  expectOneErrorLine(run({kExe, "render", kSample, "--out", dir.string(), "--environment", wide.string()}), "2:1");
  const fs::path text = dir / "notes.hdr";
  std::ofstream(text) << "not an image\n";
  expectOneErrorLine(run({kExe, "render", kSample, "--out", dir.string(), "--environment", text.string()}), text.string());
  for (const char* bad : {"--tonemap", "--background", "--exposure"})
    expectOneErrorLine(run({kExe, "render", kSample, "--out", dir.string(), bad, "sideways"}), bad);
  for (const char* ev : {"nan", "inf", "17"})
    expectOneErrorLine(run({kExe, "render", kSample, "--out", dir.string(), "--exposure", ev}), "--exposure");
}

// A uniform environment of radiance ~1 behind the model at -1 EV, no tone mapping: the
// corner shows 0.5 (188 in sRGB); at 0 EV with PBR Neutral, less than 1 (highlights compress).
TEST(CliEnvironment, AnHdrFileShowsBehindTheModelAtTheExposureAsked) {
  if (!gpu::Gpu::available()) GTEST_SKIP() << "no Vulkan device on this machine";
  const fs::path dir = scratch("environment_file");
  const fs::path hdr = writeHdr(dir / "grey.hdr", 16, 8);
  auto corner = [&](const std::string& name, std::vector<std::string> extra) {
    const fs::path out = dir / name;
    std::vector<std::string> args = {kExe, "render", kSample, "--out", out.string(), "--size", "64x64", "--validate",
                                     "--environment", hdr.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    auto r = run(args);
    EXPECT_EQ(r.status, 0) << r.err;
    auto img = loadImage(out / "frame_0000.png");
    EXPECT_TRUE(img) << (img ? "" : img.error().str());
    return img ? int(img->rgba[1]) : -1;
  };
  EXPECT_NEAR(corner("none", {"--background", "environment", "--tonemap", "none", "--exposure", "-1"}), 188, 3);
  const int neutral = corner("neutral", {"--background", "environment"});
  EXPECT_GT(neutral, 200);
  EXPECT_LT(neutral, 250) << "PBR Neutral compresses a radiance of 1";
  EXPECT_LT(corner("color", {"--background", "color"}), 40) << "--background color shows the clear colour";
}

}  // namespace
}  // namespace ossa
