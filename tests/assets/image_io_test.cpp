#include "ossa/assets/image_io.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "assets/image_codec.hpp"
#include "assets/temp_dir.hpp"
#include "support/privileges.hpp"
#include "support/process.hpp"

namespace ossa {
namespace {

std::vector<std::uint8_t> pattern(int w, int h) {
  std::vector<std::uint8_t> px(static_cast<std::size_t>(w) * h * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = &px[(static_cast<std::size_t>(y) * w + x) * 4];
      p[0] = static_cast<std::uint8_t>(x * 17);
      p[1] = static_cast<std::uint8_t>(y * 29);
      p[2] = static_cast<std::uint8_t>((x ^ y) * 7);
      p[3] = static_cast<std::uint8_t>(255 - x);
    }
  return px;
}

std::string readAll(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// CRC-32 as PNG chunks use it (no zlib dependency in the test).
std::uint32_t crc32(const char* data, std::size_t n) {
  std::uint32_t c = 0xffffffffu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= static_cast<std::uint8_t>(data[i]);
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return c ^ 0xffffffffu;
}

/// A zlib stream holding `raw` in one stored (uncompressed) deflate block.
std::string zlibStored(const std::string& raw) {
  std::string z("\x78\x01\x01", 3);
  const auto len = static_cast<std::uint16_t>(raw.size());
  z += static_cast<char>(len & 0xff);
  z += static_cast<char>(len >> 8);
  z += static_cast<char>(~len & 0xff);
  z += static_cast<char>((~len >> 8) & 0xff);
  z += raw;
  std::uint32_t a = 1, b = 0;
  for (char ch : raw) {
    a = (a + static_cast<std::uint8_t>(ch)) % 65521u;
    b = (b + a) % 65521u;
  }
  const std::uint32_t adler = (b << 16) | a;
  for (int sh = 24; sh >= 0; sh -= 8) z += static_cast<char>((adler >> sh) & 0xff);
  return z;
}

void putBe32(std::string& s, std::size_t at, std::uint32_t v) {
  s[at + 0] = static_cast<char>(v >> 24);
  s[at + 1] = static_cast<char>(v >> 16);
  s[at + 2] = static_cast<char>(v >> 8);
  s[at + 3] = static_cast<char>(v);
}

TEST(ImageIo, PngRoundTrip) {
  test::TempDir dir;
  const int w = 13, h = 7;
  const auto px = pattern(w, h);
  const auto path = dir / "pattern.png";
  const auto st = writePng(path, w, h, px);
  ASSERT_TRUE(st.ok()) << st.error().str();
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"pattern.png"});  // no temporary left
  auto img = loadImage(path);
  ASSERT_TRUE(img.ok()) << img.error().str();
  EXPECT_TRUE(img->found);
  EXPECT_EQ(img->width, w);
  EXPECT_EQ(img->height, h);
  EXPECT_EQ(img->rgba, px);
}

TEST(ImageIo, WritePngReplacesARegularFile) {
  test::TempDir dir;
  const auto path = dir.write("a.png", "old");
  const auto px = pattern(2, 2);
  ASSERT_TRUE(writePng(path, 2, 2, px).ok());
  auto img = loadImage(path);
  ASSERT_TRUE(img.ok()) << img.error().str();
  EXPECT_EQ(img->rgba, px);
}

TEST(ImageIo, WritePngRejectsWrongSizes) {
  test::TempDir dir;
  const auto px = pattern(2, 2);
  auto st = writePng(dir / "a.png", 3, 2, px);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, Errc::invalid_argument);
  st = writePng(dir / "b.png", 0, 2, {});
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, Errc::invalid_argument);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(ImageIo, GreyAndRgbExpandToRgba) {
  test::TempDir dir;
  // writePng always writes RGBA, so check the expansion with a hand-made grey PNG (1x1, value 0x80).
  // Signature, IHDR (1x1, 8-bit, colour type 0), IDAT (zlib of filter byte 0 + pixel), IEND.
  std::string png("\x89PNG\r\n\x1a\n", 8);
  auto chunk = [&png](const char* type, const std::string& data) {
    std::string c(4, '\0');
    putBe32(c, 0, static_cast<std::uint32_t>(data.size()));
    std::string body = std::string(type, 4) + data;
    const std::uint32_t crc = crc32(body.data(), body.size());
    std::string tail(4, '\0');
    putBe32(tail, 0, static_cast<std::uint32_t>(crc));
    png += c + body + tail;
  };
  std::string ihdr(13, '\0');
  putBe32(ihdr, 0, 1);
  putBe32(ihdr, 4, 1);
  ihdr[8] = 8;  // bit depth
  ihdr[9] = 0;  // grey
  chunk("IHDR", ihdr);
  chunk("IDAT", zlibStored(std::string("\x00\x80", 2)));  // filter byte 0, one grey pixel
  chunk("IEND", "");
  const auto path = dir.write("grey.png", png);
  auto img = loadImage(path);
  ASSERT_TRUE(img.ok()) << img.error().str();
  ASSERT_EQ(img->rgba.size(), 4u);
  EXPECT_EQ(img->rgba, (std::vector<std::uint8_t>{0x80, 0x80, 0x80, 255}));
}

TEST(ImageIo, RefusesHugeImageBeforeReadingPixels) {
  test::TempDir dir;
  const auto path = dir / "small.png";
  ASSERT_TRUE(writePng(path, 4, 4, pattern(4, 4)).ok());
  std::string bytes = readAll(path);
  ASSERT_GE(bytes.size(), 33u);
  ASSERT_EQ(bytes.substr(12, 4), "IHDR");
  // Claim 100000 x 100000 pixels (40 GB as RGBA8) and fix the IHDR CRC.
  putBe32(bytes, 16, 100000);
  putBe32(bytes, 20, 100000);
  const std::uint32_t crc = crc32(bytes.data() + 12, 17);
  putBe32(bytes, 29, static_cast<std::uint32_t>(crc));
  const auto huge = dir.write("huge.png", bytes);
  auto img = loadImage(huge);
  ASSERT_FALSE(img.ok());
  EXPECT_EQ(img.error().code, Errc::invalid_data);
  EXPECT_NE(img.error().message.find("100000x100000"), std::string::npos) << img.error().message;
  EXPECT_EQ(img.error().file, huge.string());
  // The limit is the caller's.
  auto small = loadImage(path, 15);
  ASSERT_FALSE(small.ok());
  EXPECT_EQ(small.error().code, Errc::invalid_data);
  EXPECT_TRUE(loadImage(path, 16).ok());
}

TEST(ImageIo, LoadErrors) {
  test::TempDir dir;
  auto missing = loadImage(dir / "missing.png");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, Errc::io);
  EXPECT_EQ(missing.error().file, (dir / "missing.png").string());

  std::filesystem::create_directory(dir / "folder.png");
  auto folder = loadImage(dir / "folder.png");
  ASSERT_FALSE(folder.ok());
  EXPECT_EQ(folder.error().code, Errc::io);
  EXPECT_NE(folder.error().message.find("is a directory"), std::string::npos);

  auto empty = loadImage(dir.write("empty.png", ""));
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.error().code, Errc::parse);

  auto garbage = loadImage(dir.write("garbage.png", "this is not an image at all"));
  ASSERT_FALSE(garbage.ok());
  EXPECT_EQ(garbage.error().code, Errc::parse);
  EXPECT_EQ(garbage.error().file, (dir / "garbage.png").string());
}

TEST(ImageIo, TruncatedPngIsAnErrorNotACrash) {
  test::TempDir dir;
  const auto path = dir / "full.png";
  ASSERT_TRUE(writePng(path, 64, 64, pattern(64, 64)).ok());
  std::string bytes = readAll(path);
  const auto cut = dir.write("cut.png", bytes.substr(0, bytes.size() / 2));
  auto img = loadImage(cut);
  ASSERT_FALSE(img.ok());
  EXPECT_EQ(img.error().code, Errc::parse);
  EXPECT_NE(img.error().message.find("cannot decode image"), std::string::npos) << img.error().message;
}

TEST(WriteFileAtomic, WritesAndReplaces) {
  test::TempDir dir;
  const auto path = dir / "out.txt";
  ASSERT_TRUE(writeFileAtomic(path, "first").ok());
  EXPECT_EQ(readAll(path), "first");
  ASSERT_TRUE(writeFileAtomic(path, "second, longer").ok());
  EXPECT_EQ(readAll(path), "second, longer");
  ASSERT_TRUE(writeFileAtomic(path, "").ok());
  EXPECT_EQ(readAll(path), "");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.txt"});
}

TEST(WriteFileAtomic, RefusesToReplaceADirectory) {
  test::TempDir dir;
  std::filesystem::create_directory(dir / "target");
  auto st = writeFileAtomic(dir / "target", "data");
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, Errc::invalid_argument);
  EXPECT_EQ(st.error().file, (dir / "target").string());
  EXPECT_TRUE(std::filesystem::is_directory(dir / "target"));
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"target"});  // no temporary left

  auto png = writePng(dir / "target", 1, 1, std::vector<std::uint8_t>{1, 2, 3, 4});
  ASSERT_FALSE(png.ok());
  EXPECT_EQ(png.error().code, Errc::invalid_argument);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"target"});
}

TEST(WriteFileAtomic, MissingParentFolderIsAnError) {
  test::TempDir dir;
  auto st = writeFileAtomic(dir / "no" / "such" / "out.txt", "x");
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, Errc::io);
  EXPECT_FALSE(std::filesystem::exists(dir / "no"));
  auto png = writePng(dir / "nope" / "a.png", 1, 1, std::vector<std::uint8_t>{1, 2, 3, 4});
  ASSERT_FALSE(png.ok());
  EXPECT_FALSE(std::filesystem::exists(dir / "nope"));
}

TEST(WriteFileAtomic, UnwritableFolderLeavesNothing) {
  test::TempDir dir;
  std::filesystem::create_directory(dir / "ro");
  std::filesystem::permissions(dir / "ro", std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  {
    test::WithoutFileOverride as_a_user;  // root too: no permission override
    ASSERT_TRUE(as_a_user.ok()) << as_a_user.error();
    auto st = writeFileAtomic(dir / "ro" / "out.txt", "x");
    EXPECT_FALSE(st.ok());
    EXPECT_EQ(st.error().code, Errc::io);
    auto png = writePng(dir / "ro" / "out.png", 1, 1, std::vector<std::uint8_t>{1, 2, 3, 4});
    EXPECT_FALSE(png.ok());
  }
  std::filesystem::permissions(dir / "ro", std::filesystem::perms::owner_all);
  EXPECT_TRUE(std::filesystem::is_empty(dir / "ro"));
}

/// Sets an environment variable for one scope (unsets it after).
struct ScopedEnv {
  const char* name;
  ScopedEnv(const char* n, const std::string& value) : name(n) { setenv(n, value.c_str(), 1); }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;
  ~ScopedEnv() { unsetenv(name); }
};

TEST(ImageCodec, SearchPathPutsAnExplicitModuleAloneAndEndsInTheBuildTree) {
  {
    setImageCodecModule("/opt/x/ossa_image_oiio.so");
    const auto paths = imageCodecSearchPath();
    setImageCodecModule({});
    ASSERT_EQ(paths.size(), 1u);
    EXPECT_EQ(paths[0], std::filesystem::path("/opt/x/ossa_image_oiio.so"));
  }
  {
    // The library itself reads no environment variable (the program passes the choice in).
    ScopedEnv env("OSSA_IMAGE_MODULE", "/opt/x/ossa_image_oiio.so");
    EXPECT_NE(imageCodecSearchPath().size(), 1u);
  }
  const auto paths = imageCodecSearchPath();
  ASSERT_GE(paths.size(), 3u);
  const auto exe = std::filesystem::read_symlink("/proc/self/exe");
  EXPECT_EQ(paths[0], exe.parent_path() / "ossa_image_oiio.so");
  EXPECT_EQ(paths[1].filename(), "ossa_image_oiio.so");
  EXPECT_EQ(paths[1].parent_path().filename(), "ossa");  // <bindir>/../lib/ossa
  // This test program runs from the build tree: the last entry is the module built beside it.
  EXPECT_EQ(paths.back(), std::filesystem::path(OSSA_BINARY_DIR) / "engine" / "ossa_image_oiio.so");
  EXPECT_TRUE(std::filesystem::is_regular_file(paths.back()));
}

TEST(ImageCodec, OpenImageIoIsMappedOnlyForAFormatBesidesPngAndJpeg) {
  test::TempDir dir;
  const auto r = test::run({OSSA_IMAGE_PROBE, dir.path().string()});
  ASSERT_TRUE(r.exited && r.status == 0) << r.out << r.err;
  EXPECT_NE(r.out.find("before=0 png=0 jpg=0 tga=1 codec=OpenImageIO "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ossa_image_oiio.so"), std::string::npos) << r.out;
}

TEST(ImageCodec, AMissingModuleIsAClearErrorForTheFormatsThatNeedIt) {
  test::TempDir dir;
  const auto module = dir / "nowhere" / "ossa_image_oiio.so";
  ScopedEnv env("OSSA_IMAGE_MODULE", module.string());
  const auto r = test::run({OSSA_IMAGE_PROBE, dir.path().string()});
  ASSERT_TRUE(r.exited) << r.err;
  EXPECT_EQ(r.status, 1);
  // PNG needs no module: it was written and read back; the TGA names the module and where it looked.
  EXPECT_TRUE(std::filesystem::exists(dir / "a.png"));
  EXPECT_NE(r.err.find((dir / "a.tga").string() + ": cannot decode image: the image codec module ossa_image_oiio.so "
                                                  "could not be loaded (set OSSA_IMAGE_MODULE to its path)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(module.string() + ": not found"), std::string::npos) << r.err;
}

TEST(ImageCodec, ALibraryThatIsNotACodecIsRefused) {
  test::TempDir dir;
  // A real module without the codec's entry point: the COLLADA importer plugin.
  ScopedEnv env("OSSA_IMAGE_MODULE", OSSA_COLLADA_PLUGIN);
  const auto r = test::run({OSSA_IMAGE_PROBE, dir.path().string()});
  ASSERT_TRUE(r.exited) << r.err;
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(std::string(OSSA_COLLADA_PLUGIN) + ": not an Ossa image codec of ABI " + std::to_string(detail::kImageCodecAbi)), std::string::npos) << r.err;
}

}  // namespace
}  // namespace ossa
