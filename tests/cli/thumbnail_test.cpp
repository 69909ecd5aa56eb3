// ossa render MODEL --thumbnail OUT.png: every corpus file gives a
// thumbnail or one error line, never a signal; three thumbnails are looked at:
// not blank, and framed (the model's projected bounds cover at least 30 % of the
// image, and what is drawn lies inside them and spans most of the image).
#include <gtest/gtest.h>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "ossa/assets/image_io.hpp"
#include "support/process.hpp"

namespace ossa::test {
namespace {

namespace fs = std::filesystem;
const std::string kExe = OSSA_EXE;
const std::string kSample = std::string(OSSA_SOURCE_DIR) + "/assets/character.dae";
const std::string kCorpus = OSSA_CORPUS_DIR;
constexpr int kSize = 96;

fs::path freshDir(const std::string& name) {
  const char* env = std::getenv("OSSA_TEST_OUT");
  fs::path p = (env && *env ? fs::path(env) : fs::temp_directory_path()) / ("thumb-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::vector<std::string> corpusFiles() {
  std::vector<std::string> files;
  std::ifstream in(kCorpus + "/MANIFEST.tsv");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line))
    if (!line.empty()) files.push_back(line.substr(0, line.find('\t')));
  return files;
}

ProcessResult thumbnail(const std::string& model, const fs::path& out, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args{kExe, "render", model, "--thumbnail", out.string(), "--size", std::to_string(kSize) + "x" + std::to_string(kSize)};
  args.insert(args.end(), extra.begin(), extra.end());
  return run(args);
}

TEST(Thumbnail, EveryCorpusFileGivesAThumbnailOrOneErrorLine) {
  if (!fs::exists(kCorpus + "/MANIFEST.tsv")) GTEST_SKIP() << "corpus not found at " << kCorpus;
  const fs::path dir = freshDir("corpus");
  int made = 0, i = 0;
  for (const std::string& f : corpusFiles()) {
    SCOPED_TRACE(f);
    const fs::path out = dir / (std::to_string(i++) + ".png");
    auto r = thumbnail(kCorpus + "/" + f, out);
    ASSERT_TRUE(r.exited) << "killed by signal " << r.status << "\n" << r.err;
    if (r.status == 0) {
      ASSERT_TRUE(fs::exists(out));
      auto j = nlohmann::json::parse(r.out);  // one JSON line
      EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1);
      EXPECT_EQ(j["thumbnail"], out.string());
      EXPECT_EQ(j["width"], kSize);
      EXPECT_GT(j["triangles"].get<int>(), 0);
      ++made;
    } else {
      EXPECT_EQ(r.status, 1);
      int errors = 0;
      for (const std::string& l : r.errLines()) errors += l.starts_with("ossa: error: ");
      EXPECT_EQ(errors, 1) << r.err;
      EXPECT_FALSE(fs::exists(out));
    }
  }
  EXPECT_GT(made, 10);
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().extension(), ".png") << "left behind: " << e.path();
}

struct Look {
  std::size_t drawn = 0;              ///< pixels unlike the background (the top-left pixel)
  int x0 = kSize, y0 = kSize, x1 = -1, y1 = -1;  ///< their bounding box
};

Look look(const ImageData& img) {
  Look l;
  const std::uint8_t* bg = img.rgba.data();
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = img.rgba.data() + (std::size_t(y) * img.width + x) * 4;
      if (std::abs(p[0] - bg[0]) + std::abs(p[1] - bg[1]) + std::abs(p[2] - bg[2]) < 24) continue;
      ++l.drawn;
      l.x0 = std::min(l.x0, x), l.y0 = std::min(l.y0, y), l.x1 = std::max(l.x1, x), l.y1 = std::max(l.y1, y);
    }
  return l;
}

class Framed : public ::testing::TestWithParam<std::string> {};

TEST_P(Framed, NotBlankAndFillsTheImage) {
  if (!fs::exists(kCorpus + "/MANIFEST.tsv")) GTEST_SKIP() << "corpus not found at " << kCorpus;
  const std::string model = kCorpus + "/" + GetParam();
  const fs::path out = freshDir(fs::path(model).stem().string()) / "t.png";
  // Without the ground square (on by default): what is drawn is then the model alone.
  auto r = thumbnail(model, out, {"--ground", "off"});
  ASSERT_TRUE(r.exited && r.status == 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  auto img = loadImage(out);
  ASSERT_TRUE(img.ok()) << img.error().str();
  ASSERT_EQ(img->width, kSize);
  ASSERT_EQ(img->height, kSize);
  const Look l = look(*img);
  const double area = double(kSize) * kSize;
  EXPECT_GT(l.drawn, area * 0.05) << "nearly blank";
  // The model's bounds, projected (the JSON line says where): at least 30 % of the image.
  const auto b = j["bounds_px"];
  const double bx0 = b[0], by0 = b[1], bx1 = b[2], by1 = b[3];
  EXPECT_GE((bx1 - bx0) * (by1 - by0), area * 0.30) << j.dump();
  // What is drawn lies inside them, and spans at least 60 % of the image in one axis.
  EXPECT_GE(l.x0, bx0 - 2);
  EXPECT_GE(l.y0, by0 - 2);
  EXPECT_LE(l.x1, bx1 + 2);
  EXPECT_LE(l.y1, by1 + 2);
  EXPECT_GE(std::max(l.x1 - l.x0, l.y1 - l.y0), kSize * 0.6) << l.x0 << "," << l.y0 << " .. " << l.x1 << "," << l.y1;
  // Mid-clip of the first clip, when there is one.
  if (!j["clip"].is_null()) {
    EXPECT_GT(j["time"].get<double>(), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Models, Framed,
                         ::testing::Values("rdiankov_collada-dom/dom/test/1.4/data/Seymour.dae",
                                           "assimp_assimp/test/models/Collada/duck.dae",
                                           "SaschaWillems_Vulkan/data/models/astroboy/astroBoy_walk.dae"),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           return std::string(p.index == 0 ? "Seymour" : p.index == 1 ? "Duck" : "AstroBoy");
                         });

TEST(Thumbnail, IdleClipAtItsMiddleAndTheJsonLine) {
  const fs::path out = freshDir("json") / "t.png";
  auto r = run({kExe, "render", kSample, "--thumbnail", out.string(), "--size", "40x30"});
  ASSERT_TRUE(r.exited && r.status == 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["clip"], "idle");  // the first clip, 0 .. 2 s
  EXPECT_DOUBLE_EQ(j["time"].get<double>(), 1.0);
  EXPECT_EQ(j["width"], 40);
  EXPECT_EQ(j["height"], 30);
  EXPECT_EQ(j["triangles"], 5568);
  EXPECT_TRUE(j["ms"].contains("total"));
  auto img = loadImage(out);
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img->width, 40);
}

// A thumbnail builds no levels of detail: at 32 px, where LOD on would draw the sample at a
// coarser level (so the two images differed while thumbnails built the chain), the default
// thumbnail is pixel for pixel the --lod off one.
TEST(Thumbnail, BuildsNoLevelsAndDrawsWhatLodOffDraws) {
  const fs::path dir = freshDir("lod");
  auto on = run({kExe, "render", kSample, "--thumbnail", (dir / "on.png").string(), "--size", "32x32"});
  auto off = run({kExe, "render", kSample, "--thumbnail", (dir / "off.png").string(), "--size", "32x32", "--lod", "off"});
  ASSERT_TRUE(on.exited && on.status == 0) << on.err;
  ASSERT_TRUE(off.exited && off.status == 0) << off.err;
  auto a = loadImage(dir / "on.png"), b = loadImage(dir / "off.png");
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->rgba, b->rgba) << "the thumbnail drew a level of detail";
  std::size_t lit = 0;
  for (std::size_t i = 0; i + 3 < a->rgba.size(); i += 4) lit += a->rgba[i] > 60 ? 1 : 0;
  EXPECT_GT(lit, 20u) << "the thumbnail shows no character";
}

TEST(Thumbnail, OutAndThumbnailTogetherIsAnError) {
  const fs::path dir = freshDir("both");
  auto r = run({kExe, "render", kSample, "--thumbnail", (dir / "t.png").string(), "--out", dir.string()});
  EXPECT_TRUE(r.exited && r.status == 1) << r.err;
  auto none = run({kExe, "render", kSample});
  EXPECT_TRUE(none.exited && none.status == 1) << none.err;
  EXPECT_NE(none.err.find("--thumbnail"), std::string::npos) << none.err;
}

TEST(Thumbnail, IntoAFolderThatIsMissingIsOneLine) {
  const fs::path out = freshDir("missing") / "no" / "t.png";
  auto r = thumbnail(kSample, out);
  EXPECT_TRUE(r.exited && r.status == 1) << r.err;
  EXPECT_EQ(r.errLines().size(), 1u) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace ossa::test
