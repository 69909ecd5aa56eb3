// JPEG through libjpeg-turbo (engine/src/assets/jpeg_codec.cpp): colour kinds
// decode to RGBA8, max_size gives PNG's sizes, bad files are errors, and
// probeImage / loadImageHeader read headers only.
#include "assets/jpeg_codec.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "assets/temp_dir.hpp"
#include "ossa/assets/image_io.hpp"
#include "support/flat_png.hpp"
#include "support/jpeg_writer.hpp"

namespace ossa {
namespace {

/// Mean absolute difference of the RGB of `rgba` from `colour`.
double meanError(const std::vector<std::uint8_t>& rgba, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  double sum = 0;
  for (std::size_t i = 0; i + 3 < rgba.size(); i += 4)
    sum += std::abs(rgba[i] - r) + std::abs(rgba[i + 1] - g) + std::abs(rgba[i + 2] - b);
  return sum / (3.0 * static_cast<double>(rgba.size() / 4));
}

bool allOpaque(const std::vector<std::uint8_t>& rgba) {
  for (std::size_t i = 3; i < rgba.size(); i += 4)
    if (rgba[i] != 255) return false;
  return true;
}

TEST(JpegCodec, SignatureIsFfD8Ff) {
  EXPECT_TRUE(detail::hasJpegSignature(std::string("\xff\xd8\xff\xe0", 4)));
  EXPECT_FALSE(detail::hasJpegSignature(std::string("\xff\xd8\x00", 3)));
  EXPECT_FALSE(detail::hasJpegSignature(std::string("\xff\xd8", 2)));
}

TEST(JpegCodec, FlatRgbDecodesToRgba8) {
  test::TempDir dir;
  const auto path = dir.write("flat.jpg", test::jpegBytes(64, 48, 3, test::flatPixels(64, 48, {200, 100, 50})));
  auto img = loadImage(path);
  ASSERT_TRUE(img) << img.error().str();
  EXPECT_TRUE(img->found);
  EXPECT_EQ(img->width, 64);
  EXPECT_EQ(img->height, 48);
  EXPECT_EQ(img->source_width, 64);
  EXPECT_EQ(img->source_height, 48);
  ASSERT_EQ(img->rgba.size(), 64u * 48u * 4u);
  EXPECT_LT(meanError(img->rgba, 200, 100, 50), 3.0);
  EXPECT_TRUE(allOpaque(img->rgba));
}

TEST(JpegCodec, GreyGradientDecodesAsGreyRgba) {
  test::TempDir dir;
  const int w = 64, h = 48;
  std::vector<std::uint8_t> px(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) px[static_cast<std::size_t>(y * w + x)] = static_cast<std::uint8_t>(x * 4);
  const auto path = dir.write("grey.jpg", test::jpegBytes(w, h, 1, px));
  auto img = loadImage(path);
  ASSERT_TRUE(img) << img.error().str();
  ASSERT_EQ(img->rgba.size(), px.size() * 4);
  double err = 0;
  for (std::size_t p = 0; p < px.size(); ++p) {
    const std::uint8_t* d = &img->rgba[p * 4];
    EXPECT_EQ(d[0], d[1]);
    EXPECT_EQ(d[0], d[2]);
    err += std::abs(d[0] - px[p]);
  }
  EXPECT_LT(err / static_cast<double>(px.size()), 3.0);
  EXPECT_TRUE(allOpaque(img->rgba));
}

TEST(JpegCodec, AdobeCmykBecomesRgb) {
  test::TempDir dir;
  // Inverted inks as Adobe stores them (255: none): no cyan, half magenta, full yellow, no black.
  const auto path = dir.write("cmyk.jpg", test::jpegBytes(16, 16, 4, test::flatPixels(16, 16, {255, 128, 0, 255})));
  auto img = loadImage(path);
  ASSERT_TRUE(img) << img.error().str();
  EXPECT_LT(meanError(img->rgba, 255, 128, 0), 3.0);
  EXPECT_TRUE(allOpaque(img->rgba));
}

TEST(JpegCodec, DecodesFromMemory) {
  const std::string bytes = test::jpegBytes(20, 10, 3, test::flatPixels(20, 10, {10, 200, 30}));
  detail::DecodedImage out;
  detail::CodecFailure f;
  const detail::JpegInput in{nullptr, reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()};
  ASSERT_TRUE(detail::decodeJpeg(in, 1u << 20, 0, out, f)) << f.message;
  EXPECT_EQ(out.width, 20);
  EXPECT_EQ(out.channels, 4);
  EXPECT_LT(meanError(out.pixels, 10, 200, 30), 3.0);
}

/// max_size gives the size the PNG path gives (fitWithin), whatever the DCT scale picked.
TEST(JpegCodec, MaxSizeGivesPngSizes) {
  test::TempDir dir;
  struct Case {
    int w, h, max_size;
  };
  for (const Case c : {Case{1000, 700, 64}, Case{640, 480, 200}, Case{300, 37, 100}, Case{100, 100, 33}, Case{37, 300, 36},
                       Case{512, 512, 256}, Case{96, 40, 96}}) {
    SCOPED_TRACE(std::to_string(c.w) + "x" + std::to_string(c.h) + " to " + std::to_string(c.max_size));
    const auto jpg = dir.write("t.jpg", test::jpegBytes(c.w, c.h, 3, test::flatPixels(c.w, c.h, {200, 100, 50})));
    const auto png = dir / "t.png";
    ASSERT_TRUE(test::writeFlatPng(png, {c.w, c.h, test::PngKind::rgb8, false, 200, 100, 50, 255}));
    auto j = loadImage(jpg, 1u << 24, c.max_size);
    auto p = loadImage(png, 1u << 24, c.max_size);
    ASSERT_TRUE(j) << j.error().str();
    ASSERT_TRUE(p) << p.error().str();
    EXPECT_EQ(j->width, p->width);
    EXPECT_EQ(j->height, p->height);
    EXPECT_EQ(j->source_width, c.w);
    EXPECT_EQ(j->source_height, c.h);
    EXPECT_EQ(j->rgba.size(), p->rgba.size());
    EXPECT_LT(meanError(j->rgba, 200, 100, 50), 3.0);
    // The header alone says the same sizes.
    auto hdr = loadImageHeader(jpg, 1u << 24, c.max_size);
    ASSERT_TRUE(hdr) << hdr.error().str();
    EXPECT_EQ(hdr->width, j->width);
    EXPECT_EQ(hdr->height, j->height);
    EXPECT_EQ(hdr->decodedBytes(), j->rgba.size());
  }
}

TEST(JpegCodec, TruncatedFileIsAnError) {
  test::TempDir dir;
  const std::string full = test::jpegBytes(64, 64, 3, test::flatPixels(64, 64, {1, 2, 3}));
  for (const std::size_t keep : {full.size() / 2, full.size() - 2, std::size_t{10}, std::size_t{3}}) {
    SCOPED_TRACE(keep);
    const auto path = dir.write("cut.jpg", full.substr(0, keep));
    auto img = loadImage(path);
    ASSERT_FALSE(img);
    EXPECT_EQ(img.error().code, Errc::parse);
    EXPECT_NE(img.error().message.find("cannot decode JPEG image: "), std::string::npos) << img.error().str();
    EXPECT_EQ(img.error().file, path.string());
  }
  // Half a file: libjpeg would pad it with grey and warn; here it is an error saying so.
  auto half = loadImage(dir.write("half.jpg", full.substr(0, full.size() / 2)));
  ASSERT_FALSE(half);
  EXPECT_NE(half.error().message.find("Premature end of JPEG file"), std::string::npos) << half.error().str();
}

TEST(JpegCodec, GarbageAfterTheSignatureIsAnError) {
  test::TempDir dir;
  std::mt19937 rng(7);
  for (int i = 0; i < 50; ++i) {
    std::string bytes("\xff\xd8\xff", 3);
    const std::size_t n = 1 + rng() % 4000;
    for (std::size_t k = 0; k < n; ++k) bytes += static_cast<char>(rng() & 0xff);
    const auto path = dir.write("junk.jpg", bytes);
    auto img = loadImage(path);
    EXPECT_FALSE(img) << "seed step " << i;
    auto info = probeImage(path);
    if (info) {
      EXPECT_GT(info->width, 0);  // a header may parse by chance; the pixels never do
    }
  }
}

/// Patches the first SOFn's height and width (big-endian, after precision).
std::string withDeclaredSize(std::string jpg, int w, int h) {
  for (std::size_t i = 2; i + 9 < jpg.size(); ++i) {
    const auto m = static_cast<unsigned char>(jpg[i + 1]);
    if (static_cast<unsigned char>(jpg[i]) == 0xff && (m == 0xc0 || m == 0xc1 || m == 0xc2)) {
      jpg[i + 5] = static_cast<char>(h >> 8);
      jpg[i + 6] = static_cast<char>(h & 0xff);
      jpg[i + 7] = static_cast<char>(w >> 8);
      jpg[i + 8] = static_cast<char>(w & 0xff);
      return jpg;
    }
  }
  ADD_FAILURE() << "no SOF marker";
  return jpg;
}

TEST(JpegCodec, ABombIsRefusedBeforeItsPixelsAreAllocated) {
  test::TempDir dir;
  const std::string small = test::jpegBytes(16, 16, 3, test::flatPixels(16, 16, {9, 9, 9}));
  const auto path = dir.write("bomb.jpg", withDeclaredSize(small, 60000, 60000));
  auto img = loadImage(path);  // 3.6e9 pixels: 14 GB of RGBA, over the default limit
  ASSERT_FALSE(img);
  EXPECT_EQ(img.error().code, Errc::invalid_data);
  EXPECT_NE(img.error().message.find("image is 60000x60000 (3600000000 pixels), over the limit of"), std::string::npos)
      << img.error().str();
  auto info = probeImage(path);
  ASSERT_FALSE(info);
  EXPECT_EQ(info.error().message, img.error().message);
}

/// `jpg` cut a few bytes into its entropy-coded data: the header is whole, the pixels are not.
std::string cutAfterScanHeader(const std::string& jpg) {
  const std::size_t sos = jpg.find("\xff\xda");
  if (sos == std::string::npos || sos + 4 > jpg.size()) {
    ADD_FAILURE() << "no SOS marker";
    return jpg;
  }
  const std::size_t len = (static_cast<unsigned char>(jpg[sos + 2]) << 8) | static_cast<unsigned char>(jpg[sos + 3]);
  return jpg.substr(0, sos + 2 + len + 4);
}

TEST(ImageProbe, ReadsPngAndJpegHeadersOnly) {
  test::TempDir dir;
  const std::string rgb = test::jpegBytes(40, 24, 3, test::flatPixels(40, 24, {5, 6, 7}));
  const std::string grey = test::jpegBytes(33, 17, 1, test::flatPixels(33, 17, {80}));
  const auto cut_rgb = dir.write("rgb.jpg", cutAfterScanHeader(rgb));
  const auto cut_grey = dir.write("grey.jpg", cutAfterScanHeader(grey));
  ASSERT_FALSE(loadImage(cut_rgb));
  auto a = probeImage(cut_rgb);
  ASSERT_TRUE(a) << a.error().str();
  EXPECT_EQ(a->width, 40);
  EXPECT_EQ(a->height, 24);
  EXPECT_EQ(a->channels, 3);
  auto b = probeImage(cut_grey);
  ASSERT_TRUE(b) << b.error().str();
  EXPECT_EQ(b->width, 33);
  EXPECT_EQ(b->height, 17);
  EXPECT_EQ(b->channels, 1);

  const auto png_rgb = dir / "rgb.png";
  const auto png_ga = dir / "ga.png";
  ASSERT_TRUE(test::writeFlatPng(png_rgb, {70, 30, test::PngKind::rgb8, false, 1, 2, 3, 255}));
  ASSERT_TRUE(test::writeFlatPng(png_ga, {9, 11, test::PngKind::grey_alpha8, false, 1, 2, 3, 128}));
  auto c = probeImage(png_rgb);
  ASSERT_TRUE(c) << c.error().str();
  EXPECT_EQ(c->width, 70);
  EXPECT_EQ(c->height, 30);
  EXPECT_EQ(c->channels, 3);
  auto d = probeImage(png_ga);
  ASSERT_TRUE(d) << d.error().str();
  EXPECT_EQ(d->width, 9);
  EXPECT_EQ(d->height, 11);
  EXPECT_EQ(d->channels, 2);
}

TEST(ImageProbe, HeaderOnlyImageHasSizesButNoPixels) {
  test::TempDir dir;
  const auto png = dir / "big.png";
  ASSERT_TRUE(test::writeFlatPng(png, {300, 200, test::PngKind::rgb8, false, 1, 2, 3, 255}));
  auto full = loadImage(png, 1u << 20, 64);
  auto hdr = loadImageHeader(png, 1u << 20, 64);
  ASSERT_TRUE(full && hdr);
  EXPECT_TRUE(hdr->found);
  EXPECT_TRUE(hdr->header_only);
  EXPECT_TRUE(hdr->rgba.empty());
  EXPECT_EQ(hdr->width, full->width);
  EXPECT_EQ(hdr->height, full->height);
  EXPECT_EQ(hdr->source_width, 300);
  EXPECT_EQ(hdr->source_height, 200);
  EXPECT_EQ(hdr->file_bytes, full->file_bytes);
  EXPECT_EQ(hdr->decodedBytes(), full->rgba.size());
  EXPECT_FALSE(full->header_only);
  // Over max_pixels: the same refusal as a decode.
  auto refused = loadImageHeader(png, 1000, 0);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().message, loadImage(png, 1000, 0).error().message);
}

}  // namespace
}  // namespace ossa
