// Test helper for ImageCodec.* (tests/assets/image_io_test.cpp): reports
// whether OpenImageIO is mapped into this process before any image call,
// after writing and reading a PNG (libpng, built in), after reading and probing
// a JPEG (libjpeg-turbo, built in), and after reading a TGA (the OpenImageIO
// module). Works in the folder argv[1].
// Prints "before=<0|1> png=<0|1> jpg=<0|1> tga=<0|1> codec=<description>" and exits 0,
// or prints the error and exits 1.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "ossa/assets/image_io.hpp"
#include "support/jpeg_writer.hpp"

namespace {

bool oiioMapped() {
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);)
    if (line.find("libOpenImageIO") != std::string::npos) return true;
  return false;
}

bool readBack(const std::filesystem::path& path, const std::vector<std::uint8_t>& expected) {
  auto img = ossa::loadImage(path);
  if (!img) {
    std::fprintf(stderr, "%s\n", img.error().str().c_str());
    return false;
  }
  if (img->width != 2 || img->height != 2 || img->rgba != expected) {
    std::fprintf(stderr, "%s: the pixels read back differ from those written\n", path.c_str());
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s FOLDER\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  // Like the ossa program: the environment chooses the module, the library is told.
  if (const char* module = std::getenv("OSSA_IMAGE_MODULE"); module && *module) ossa::setImageCodecModule(module);
  const bool before = oiioMapped();
  // 2x2 RGBA, row 0 on top: red, green / blue, half-transparent white.
  const std::vector<std::uint8_t> px = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 128};
  if (auto st = ossa::writePng(dir / "a.png", 2, 2, px); !st) {
    std::fprintf(stderr, "%s\n", st.error().str().c_str());
    return 1;
  }
  if (!readBack(dir / "a.png", px)) return 1;
  const bool png = oiioMapped();

  const std::string jpg = ossa::test::jpegBytes(8, 8, 3, ossa::test::flatPixels(8, 8, {200, 100, 50}));
  std::ofstream(dir / "a.jpg", std::ios::binary) << jpg;
  auto decoded = ossa::loadImage(dir / "a.jpg");
  auto probed = ossa::probeImage(dir / "a.jpg");
  if (!decoded || !probed || decoded->width != 8 || probed->width != 8) {
    std::fprintf(stderr, "%s: the JPEG did not read back\n", (dir / "a.jpg").c_str());
    return 1;
  }
  const bool jpeg = oiioMapped();

  // The same pixels as an uncompressed 32-bit TGA, top-left origin, BGRA.
  std::string tga(18, '\0');
  tga[2] = 2;                                            // uncompressed true-colour
  tga[12] = 2, tga[14] = 2;                              // width, height
  tga[16] = 32, tga[17] = static_cast<char>(0x20 | 8);  // bits per pixel; top-left, 8 alpha bits
  for (std::size_t p = 0; p < 4; ++p)
    for (int c : {2, 1, 0, 3}) tga.push_back(static_cast<char>(px[p * 4 + static_cast<std::size_t>(c)]));
  std::ofstream(dir / "a.tga", std::ios::binary) << tga;
  if (!readBack(dir / "a.tga", px)) return 1;

  auto info = ossa::imageCodecInfo();
  std::printf("before=%d png=%d jpg=%d tga=%d codec=%s\n", before ? 1 : 0, png ? 1 : 0, jpeg ? 1 : 0, oiioMapped() ? 1 : 0,
              info ? info->c_str() : "?");
  return 0;
}
