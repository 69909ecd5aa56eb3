// Textures over a maximum size are box-filtered down while they are decoded
// (engine/src/assets/image_downscale.cpp, the row path of png_codec.cpp): every
// PNG kind keeps a flat colour, the aspect is kept, and small images are untouched.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <utility>

#include "assets/temp_dir.hpp"
#include "ossa/assets/image_io.hpp"
#include "support/flat_png.hpp"

namespace ossa {
namespace {

using test::FlatPng;
using test::TempDir;
using test::PngKind;

/// The number of pixels of `img` that differ from (r, g, b, a).
std::size_t offColor(const ImageData& img, int r, int g, int b, int a) {
  std::size_t off = 0;
  for (std::size_t i = 0; i + 3 < img.rgba.size(); i += 4)
    if (img.rgba[i] != r || img.rgba[i + 1] != g || img.rgba[i + 2] != b || img.rgba[i + 3] != a) ++off;
  return off;
}

/// The size loadImage shrinks `w`x`h` to for a limit of `max`: the longest side
/// becomes `max`, the other keeps the aspect (rounded down, at least 1).
std::pair<int, int> fitted(int w, int h, int max) {
  const int longest = std::max(w, h);
  if (longest <= max) return {w, h};
  return {std::max(1, static_cast<int>(std::int64_t{w} * max / longest)), std::max(1, static_cast<int>(std::int64_t{h} * max / longest))};
}

struct Kind {
  const char* name;
  FlatPng png;
  int r, g, b, a;  ///< the colour every decoded pixel has
};

class FlatDownscale : public ::testing::TestWithParam<Kind> {};

TEST_P(FlatDownscale, KeepsTheColor) {
  TempDir dir;
  const Kind& k = GetParam();
  const auto path = dir / (std::string(k.name) + ".png");
  ASSERT_TRUE(test::writeFlatPng(path, k.png));
  auto img = loadImage(path, 16384ull * 16384ull, 64);
  ASSERT_TRUE(img.ok()) << img.error().str();
  EXPECT_EQ(img->source_width, k.png.width);
  EXPECT_EQ(img->source_height, k.png.height);
  const auto [want_w, want_h] = fitted(k.png.width, k.png.height, 64);
  EXPECT_EQ(img->width, want_w);
  EXPECT_EQ(img->height, want_h);
  ASSERT_EQ(img->rgba.size(), static_cast<std::size_t>(img->width) * img->height * 4);
  EXPECT_EQ(offColor(*img, k.r, k.g, k.b, k.a), 0u);
  // Within the limit the full-size path gives the same colour, except for 16-bit
  // files: libpng's simplified API takes those as linear and converts them to sRGB
  // (docs/reliability.md, "Trusted inputs"); the row path scales them to 8 bits.
  auto full = loadImage(path, 16384ull * 16384ull, 0);
  ASSERT_TRUE(full.ok()) << full.error().str();
  EXPECT_EQ(full->width, k.png.width);
  if (k.png.kind != PngKind::rgba16) {
    EXPECT_EQ(offColor(*full, k.r, k.g, k.b, k.a), 0u);
  }
}

const Kind kKinds[] = {
    {"rgb8", {301, 203, PngKind::rgb8, false, 200, 100, 50, 255}, 200, 100, 50, 255},
    {"rgb8_interlaced", {301, 203, PngKind::rgb8, true, 200, 100, 50, 255}, 200, 100, 50, 255},
    {"rgba16", {257, 130, PngKind::rgba16, false, 200, 100, 50, 128}, 200, 100, 50, 128},
    {"rgba16_interlaced", {257, 130, PngKind::rgba16, true, 200, 100, 50, 128}, 200, 100, 50, 128},
    {"palette", {200, 300, PngKind::palette, false, 10, 220, 30, 255}, 10, 220, 30, 255},
    {"palette_trns_interlaced", {200, 300, PngKind::palette, true, 10, 220, 30, 77}, 10, 220, 30, 77},
    {"grey_alpha", {130, 129, PngKind::grey_alpha8, false, 90, 0, 0, 200}, 90, 90, 90, 200},
    {"grey_alpha_interlaced", {130, 129, PngKind::grey_alpha8, true, 90, 0, 0, 200}, 90, 90, 90, 200},
    {"one_row_interlaced", {1000, 1, PngKind::rgb8, true, 1, 2, 3, 255}, 1, 2, 3, 255},
    {"two_rows_interlaced", {1000, 2, PngKind::rgb8, true, 1, 2, 3, 255}, 1, 2, 3, 255},
    {"tall_interlaced", {3, 1000, PngKind::rgb8, true, 1, 2, 3, 255}, 1, 2, 3, 255},
    {"barely_over_interlaced", {100, 70, PngKind::rgba16, true, 40, 50, 60, 70}, 40, 50, 60, 70},
};

std::string kindName(const ::testing::TestParamInfo<Kind>& info) { return info.param.name; }

INSTANTIATE_TEST_SUITE_P(Kinds, FlatDownscale, ::testing::ValuesIn(kKinds), kindName);

TEST(ImageDownscale, SmallImageUntouched) {
  TempDir dir;
  const auto path = dir / "small.png";
  ASSERT_TRUE(test::writeFlatPng(path, {64, 32, PngKind::rgb8, false, 1, 2, 3, 255}));
  auto img = loadImage(path, 16384ull * 16384ull, 64);
  ASSERT_TRUE(img.ok()) << img.error().str();
  EXPECT_EQ(img->width, 64);
  EXPECT_EQ(img->height, 32);
  EXPECT_EQ(img->source_width, 64);
  EXPECT_GT(img->file_bytes, 0u);
}

// Formats other than PNG go through the OpenImageIO module, which box-filters
// scanline files row by row (docs/reliability.md, "Trusted inputs").
TEST(ImageDownscale, OtherFormatsShrunkByTheModule) {
  TempDir dir;
  const int w = 300, h = 200;
  std::string tga(18, '\0');
  tga[2] = 2;  // uncompressed true colour
  tga[12] = static_cast<char>(w & 0xff);
  tga[13] = static_cast<char>(w >> 8);
  tga[14] = static_cast<char>(h & 0xff);
  tga[15] = static_cast<char>(h >> 8);
  tga[16] = 24;
  for (int i = 0; i < w * h; ++i) tga += std::string{char(50), char(100), char(200)};  // BGR
  const auto path = dir.write("flat.tga", tga);
  auto img = loadImage(path, 16384ull * 16384ull, 64);
  ASSERT_TRUE(img.ok()) << img.error().str();
  EXPECT_EQ(img->width, 64);
  EXPECT_EQ(img->height, 42);
  EXPECT_EQ(img->source_width, w);
  EXPECT_EQ(offColor(*img, 200, 100, 50, 255), 0u);
}

TEST(ImageDownscale, GreyTgaShrunkByTheModule) {
  TempDir dir;
  const int w = 90, h = 300;
  std::string tga(18, '\0');
  tga[2] = 3;  // uncompressed grey
  tga[12] = static_cast<char>(w);
  tga[14] = static_cast<char>(h & 0xff);
  tga[15] = static_cast<char>(h >> 8);
  tga[16] = 8;
  tga += std::string(static_cast<std::size_t>(w) * h, char(77));
  const auto path = dir.write("grey.tga", tga);
  auto img = loadImage(path, 16384ull * 16384ull, 100);
  ASSERT_TRUE(img.ok()) << img.error().str();
  EXPECT_EQ(img->width, 30);
  EXPECT_EQ(img->height, 100);
  EXPECT_EQ(offColor(*img, 77, 77, 77, 255), 0u);
}

TEST(ImageDownscale, TruncatedBombIsAnError) {
  TempDir dir;
  const auto path = dir / "bomb.png";
  ASSERT_TRUE(test::writeFlatPng(path, {2000, 2000, PngKind::rgb8, false, 1, 2, 3, 255}));
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
  auto img = loadImage(path, 16384ull * 16384ull, 64);
  ASSERT_FALSE(img.ok());
  EXPECT_EQ(img.error().code, Errc::parse) << img.error().str();
}

}  // namespace
}  // namespace ossa
