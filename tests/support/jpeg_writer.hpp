#pragma once
// Writes small JPEGs with libjpeg's compressor, for tests of the JPEG decoder
// (tests link JPEG::JPEG for it; the engine links it privately).
#include <cstdio>
#include <jpeglib.h>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

namespace ossa::test {

/// `width`x`height` pixels of `components` (1 grey, 3 RGB, 4 CMYK as stored:
/// libjpeg writes an Adobe marker, so a reader takes them as inverted inks),
/// row 0 on top, as JPEG bytes of `quality`.
inline std::string jpegBytes(int width, int height, int components, const std::vector<std::uint8_t>& px, int quality = 95) {
  jpeg_compress_struct c{};
  jpeg_error_mgr err{};
  c.err = jpeg_std_error(&err);  // a test writes valid input: the default handler is fine here
  jpeg_create_compress(&c);
  unsigned char* out = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&c, &out, &size);
  c.image_width = static_cast<JDIMENSION>(width);
  c.image_height = static_cast<JDIMENSION>(height);
  c.input_components = components;
  c.in_color_space = components == 1 ? JCS_GRAYSCALE : components == 3 ? JCS_RGB : JCS_CMYK;
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, quality, TRUE);
  jpeg_start_compress(&c, TRUE);
  const std::size_t stride = static_cast<std::size_t>(width) * static_cast<std::size_t>(components);
  while (c.next_scanline < c.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(px.data() + c.next_scanline * stride);
    jpeg_write_scanlines(&c, &row, 1);
  }
  jpeg_finish_compress(&c);
  jpeg_destroy_compress(&c);
  std::string bytes(reinterpret_cast<const char*>(out), size);
  std::free(out);
  return bytes;
}

/// A flat colour of `components` channels.
inline std::vector<std::uint8_t> flatPixels(int width, int height, std::vector<std::uint8_t> colour) {
  std::vector<std::uint8_t> px;
  px.reserve(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * colour.size());
  for (int i = 0; i < width * height; ++i) px.insert(px.end(), colour.begin(), colour.end());
  return px;
}

}  // namespace ossa::test
