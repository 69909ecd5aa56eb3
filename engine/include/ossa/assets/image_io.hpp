#pragma once
// Image files: decoding textures, writing frames.
//
// PNG goes through libpng and JPEG through libjpeg-turbo, both linked into the
// engine (a file is told by its first bytes, not its name). Every other format goes
// through OpenImageIO, which lives in a module, ossa_image_oiio.so, that the
// engine loads the first time it decodes such a file, so that a program which
// only reads and writes PNG and JPEG does not map OpenImageIO's ~250 libraries (about
// 120 MB resident). The module is looked for, in this order: the path given to
// setImageCodecModule() (alone, when set; the `ossa` program passes $OSSA_IMAGE_MODULE,
// the library reads no environment variable); beside the running program; <program>/../lib/ossa/ (an installed tree); the install
// prefix's lib/ossa/; the build tree the engine was built in.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "ossa/assets/model_asset.hpp"
#include "ossa/core/result.hpp"

namespace ossa {

/// Decodes PNG, JPEG, or any format OpenImageIO reads, into RGBA8 (grey/RGB expanded, alpha = 255).
/// Reads the header first and refuses images over `max_pixels` before allocating.
/// An image with a side over `max_size` (> 0; 0: no limit) is box-filtered down
/// to fit (aspect kept). JPEG is decoded at the smallest DCT scale (n/8) still
/// at least that size and then box-filtered, so the size is the same as PNG's.
/// PNG, JPEG and scanline files OpenImageIO reads, shrink
/// while they are decoded, row by row, so only the output and one row are held;
/// tiled files are decoded at full size and then shrunk. source_width/height
/// keep the declared size.
Result<ImageData> loadImage(const std::filesystem::path& path, std::uint64_t max_pixels = 16384ull * 16384ull,
                            int max_size = 0);

/// An image as 32-bit floats, `channels` per pixel, row 0 at the top (HDR radiance as stored).
struct FloatImageData {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<float> pixels;
};

/// Decodes an .hdr, .exr (or any format OpenImageIO reads, not PNG or JPEG) as floats,
/// refusing more than `max_pixels` before allocating. Errors name the file.
Result<FloatImageData> loadImageFloat(const std::filesystem::path& path, std::uint64_t max_pixels);

/// What an image file declares, read from its header without decoding pixels.
struct ImageInfo {
  int width = 0;
  int height = 0;
  int channels = 0;  ///< what loadImage expands to RGBA8: 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA
};

/// Reads the header of `path` only (PNG, JPEG; other formats through the
/// module, which opens the file without reading its pixels). Refuses images
/// over `max_pixels` with the error loadImage would give. Data it cannot see
/// without decoding (corrupt pixel data) is not checked.
Result<ImageInfo> probeImage(const std::filesystem::path& path, std::uint64_t max_pixels = 16384ull * 16384ull);

/// What loadImage(path, max_pixels, max_size) describes, without pixels: found,
/// width/height as loadImage would decode them, source size, file_bytes;
/// `rgba` empty and `header_only` true. For tools that report (ossa inspect).
Result<ImageData> loadImageHeader(const std::filesystem::path& path, std::uint64_t max_pixels = 16384ull * 16384ull,
                                  int max_size = 0);

/// Writes RGBA8 pixels (row 0 at the top) as PNG atomically: to a temporary
/// file beside `path`, then renamed. On failure nothing is left at `path` and
/// no temporary file remains. Refuses to replace something that is not a regular file.
Status writePng(const std::filesystem::path& path, int width, int height, std::span<const std::uint8_t> rgba);

/// Chooses the image codec module explicitly (empty: the default search, see the
/// top of this file). Takes effect only before the first decode that needs the
/// module (it is loaded once per process); the program decides, e.g. from its
/// environment, and passes it in.
void setImageCodecModule(std::filesystem::path module);

/// Where the image codec module is looked for, in order (see the top of this file).
std::vector<std::filesystem::path> imageCodecSearchPath();

/// Loads the image codec module if not yet loaded and describes it
/// ("OpenImageIO 2.4.7 (/usr/lib/ossa/ossa_image_oiio.so)"), or says why it
/// cannot be loaded (Errc::not_found, with every path tried).
Result<std::string> imageCodecInfo();

/// Writes `bytes` to `path` atomically, with the same rules as writePng.
Status writeFileAtomic(const std::filesystem::path& path, std::string_view bytes);

}  // namespace ossa
