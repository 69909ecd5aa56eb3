#pragma once
// Writes flat-colour PNGs of any size, kind and interlacing with libpng, one row
// at a time, so a test can make an image bomb (a small file declaring 16384x16384
// pixels) without holding its pixels.
#include <png.h>
#include <zlib.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <vector>

namespace ossa::test {

/// What the file stores; the colour is always the same RGBA.
enum class PngKind { rgb8, rgba16, palette, grey_alpha8 };

struct FlatPng {
  int width = 1, height = 1;
  PngKind kind = PngKind::rgb8;
  bool interlaced = false;
  std::uint8_t r = 200, g = 100, b = 50, a = 255;  ///< grey_alpha8 stores r as grey
};

namespace detail {

inline int colorType(PngKind k) {
  switch (k) {
    case PngKind::rgb8: return PNG_COLOR_TYPE_RGB;
    case PngKind::rgba16: return PNG_COLOR_TYPE_RGB_ALPHA;
    case PngKind::palette: return PNG_COLOR_TYPE_PALETTE;
    case PngKind::grey_alpha8: return PNG_COLOR_TYPE_GRAY_ALPHA;
  }
  return PNG_COLOR_TYPE_RGB;
}

/// One row of the flat colour as the file stores it.
inline std::vector<png_byte> flatRow(const FlatPng& p) {
  std::vector<png_byte> px;
  for (int x = 0; x < p.width; ++x) {
    switch (p.kind) {
      case PngKind::rgb8: px.insert(px.end(), {p.r, p.g, p.b}); break;
      case PngKind::rgba16: px.insert(px.end(), {p.r, p.r, p.g, p.g, p.b, p.b, p.a, p.a}); break;
      case PngKind::palette: px.push_back(0); break;
      case PngKind::grey_alpha8: px.insert(px.end(), {p.r, p.a}); break;
    }
  }
  return px;
}

}  // namespace detail

/// Writes `p` to `path`; false on failure.
inline bool writeFlatPng(const std::filesystem::path& path, const FlatPng& p) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return false;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    return false;
  }
  png_init_io(png, f);
  png_set_compression_level(png, 9);  // a flat colour: ~1000:1, and fast (every match is the longest)
  png_set_filter(png, 0, PNG_FILTER_NONE);
  const int depth = p.kind == PngKind::rgba16 ? 16 : 8;
  png_set_IHDR(png, info, static_cast<png_uint_32>(p.width), static_cast<png_uint_32>(p.height), depth,
               detail::colorType(p.kind), p.interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_color color{p.r, p.g, p.b};
  png_byte alpha = p.a;
  if (p.kind == PngKind::palette) {
    png_set_PLTE(png, info, &color, 1);
    if (p.a != 255) png_set_tRNS(png, info, &alpha, 1, nullptr);
  }
  png_write_info(png, info);
  std::vector<png_byte> row = detail::flatRow(p);
  const int passes = png_set_interlace_handling(png);
  for (int pass = 0; pass < passes; ++pass)
    for (int y = 0; y < p.height; ++y) png_write_row(png, row.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return std::fclose(f) == 0;
}

}  // namespace ossa::test
