#pragma once
// Image files through OpenImageIO: decoding textures, writing frames.
#include <cstdint>
#include <filesystem>
#include <span>

#include "ossa/assets/model_asset.hpp"
#include "ossa/core/result.hpp"

namespace ossa {

/// Decodes any format OpenImageIO reads into RGBA8 (grey/RGB expanded, alpha = 255).
/// Reads the header first and refuses images over `max_pixels` before allocating.
Result<ImageData> loadImage(const std::filesystem::path& path, std::uint64_t max_pixels = 16384ull * 16384ull);

/// Writes RGBA8 pixels (row 0 at the top) as PNG atomically: to a temporary
/// file beside `path`, then renamed. On failure nothing is left at `path` and
/// no temporary file remains. Refuses to replace something that is not a regular file.
Status writePng(const std::filesystem::path& path, int width, int height, std::span<const std::uint8_t> rgba);

/// Writes `bytes` to `path` atomically, with the same rules as writePng.
Status writeFileAtomic(const std::filesystem::path& path, std::string_view bytes);

}  // namespace ossa
