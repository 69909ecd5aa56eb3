#pragma once
// JPEG through libjpeg-turbo, built into the engine: most .glb characters embed
// JPEG textures, and the OpenImageIO module (image_codec.hpp) costs some 250
// shared libraries to load. Grey, YCbCr/RGB and CMYK/YCCK (plain or Adobe's
// inverted) become RGBA8 with alpha 255. Every libjpeg error and warning
// (a truncated file, corrupt entropy data) fails the decode with its message:
// libjpeg's own error handler would call exit().
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "assets/image_codec.hpp"

namespace ossa::detail {

/// True when `head` (the file's first bytes) starts with a JPEG SOI and a marker: FF D8 FF.
bool hasJpegSignature(std::string_view head);

/// Where a JPEG is read from: a file (`path`) or bytes in memory (`data`, `size`).
struct JpegInput {
  const char* path = nullptr;          ///< read this file when set
  const std::uint8_t* data = nullptr;  ///< else these bytes
  std::size_t size = 0;
};

/// Reads the header only: the declared size and the channels it decodes to
/// (1 grey, 3 colour; no JPEG has alpha). Refuses more than `max_pixels`.
bool probeJpeg(const JpegInput& in, std::uint64_t max_pixels, ImageHeader& out, CodecFailure& failure);

/// Decodes into RGBA8 (out.channels 4); reads the header first and refuses more
/// than `max_pixels` before allocating. An image with a side over `max_size`
/// (> 0) is decoded at the smallest DCT scale (n/8) that is still at least
/// fitWithin(max_size), then box-filtered to exactly that size, row by row.
/// out.source_width/height say what the file declares.
bool decodeJpeg(const JpegInput& in, std::uint64_t max_pixels, int max_size, DecodedImage& out, CodecFailure& failure);

}  // namespace ossa::detail
