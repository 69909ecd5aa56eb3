#pragma once
// PNG through libpng's simplified API, built into the engine: the format of
// every frame Ossa writes and of most textures. Other formats go to the
// OpenImageIO module (image_codec.hpp).
#include <cstdint>
#include <string_view>

#include "assets/image_codec.hpp"

namespace ossa::detail {

/// True when `head` (the file's first bytes) starts with PNG's 8-byte signature.
bool hasPngSignature(std::string_view head);

/// Decodes `path` into RGBA8, straight alpha (grey, palette and 16-bit expanded
/// or reduced); reads the header first and refuses more than `max_pixels`
/// before allocating. out.channels is 4. An image with a side over `max_size`
/// (> 0) is box-filtered down while it is decoded, row by row, so that only the
/// output and a row are held; an interlaced one is sampled from its last Adam7
/// pass (every odd row). out.source_width/height say what the file declares.
bool decodePng(const char* path, std::uint64_t max_pixels, int max_size, DecodedImage& out, CodecFailure& failure);

/// Reads the header of `path` only: its size and channels (alpha from tRNS too);
/// refuses more than `max_pixels` with the message decodePng gives.
bool probePng(const char* path, std::uint64_t max_pixels, ImageHeader& out, CodecFailure& failure);

/// Writes `width`x`height` RGBA8 (straight alpha, row 0 on top) as PNG to `path`.
bool encodePng(const char* path, int width, int height, const std::uint8_t* rgba, CodecFailure& failure);

}  // namespace ossa::detail
