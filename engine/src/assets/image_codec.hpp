#pragma once
// The interface between the engine and its image codec module
// (engine/modules/image_oiio, built as ossa_image_oiio.so).
//
// OpenImageIO pulls in some 250 shared libraries (OpenCV, GDAL, FFmpeg, ...),
// ~120 MB resident before it decodes a pixel. The engine therefore does not
// link it: PNG, which every frame and most textures are, goes through libpng
// (png_codec.hpp), and image_io.cpp loads this module with dlopen() the first
// time a program decodes any other format (TGA, DDS, TIFF, EXR, ...); JPEG goes
// through libjpeg-turbo (jpeg_codec.hpp).
// Both sides are built by the same project with the same compiler, so the
// table may use C++ types; `abi` guards against a stale module.
#include <cstdint>
#include <string>
#include <vector>

#include "ossa/core/result.hpp"

namespace ossa::detail {

inline constexpr std::uint32_t kImageCodecAbi = 4;  ///< 2: decode takes max_size; 3: probe; 4: decode_float

/// Pixels as the file stores them, 8 bits per channel, `channels` per pixel.
struct DecodedImage {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<std::uint8_t> pixels;
  int source_width = 0;   ///< as the file declares it; 0: the same as width
  int source_height = 0;  ///< as the file declares it; 0: the same as height
};

/// Pixels as 32-bit floats (HDR files: linear radiance as stored), `channels` per pixel.
struct DecodedFloatImage {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<float> pixels;
};

/// What a header declares, read without decoding pixels.
struct ImageHeader {
  int width = 0;
  int height = 0;
  int channels = 0;  ///< what RGBA8 is expanded from: 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA
};

/// Failure of a codec call: the code and a message without the file name.
struct CodecFailure {
  Errc code = Errc::io;
  std::string message;
};

/// Sets `f` and returns false: `return fail(f, Errc::parse, "...")`.
inline bool fail(CodecFailure& f, Errc code, std::string message) {
  f.code = code;
  f.message = std::move(message);
  return false;
}

/// The checks both codecs make on a header before allocating its pixels: a
/// positive size and channel count, and at most `max_pixels` pixels.
inline bool checkImageSize(std::int64_t width, std::int64_t height, int channels, std::uint64_t max_pixels, CodecFailure& f) {
  if (width <= 0 || height <= 0 || channels <= 0)
    return fail(f, Errc::invalid_data,
                "image has invalid size " + std::to_string(width) + "x" + std::to_string(height) + " with " +
                    std::to_string(channels) + " channels");
  const std::uint64_t pixels = static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height);
  if (pixels > max_pixels)
    return fail(f, Errc::invalid_data,
                "image is " + std::to_string(width) + "x" + std::to_string(height) + " (" + std::to_string(pixels) +
                    " pixels), over the limit of " + std::to_string(max_pixels));
  return true;
}

struct ImageCodec {
  std::uint32_t abi;     ///< kImageCodecAbi of the module's build
  const char* name;      ///< "OpenImageIO 2.4.7", for messages
  /// Decodes `path`; reads the header first and refuses images of more than
  /// `max_pixels` before allocating. An image with a side over `max_size` (> 0)
  /// may come back shrunk to fit (scanline files are box-filtered row by row;
  /// the caller shrinks what is still too large). false with `failure` set on error.
  bool (*decode)(const char* path, std::uint64_t max_pixels, int max_size, DecodedImage& out, CodecFailure& failure);
  /// Reads the header of `path` only (no pixels); refuses more than `max_pixels`
  /// with the message decode would give. false with `failure` set on error.
  bool (*probe)(const char* path, std::uint64_t max_pixels, ImageHeader& out, CodecFailure& failure);
  /// Decodes `path` as floats (no shrinking); refuses more than `max_pixels` before allocating.
  bool (*decode_float)(const char* path, std::uint64_t max_pixels, DecodedFloatImage& out, CodecFailure& failure);
};

}  // namespace ossa::detail

/// The module's one exported symbol.
extern "C" const ossa::detail::ImageCodec* ossa_image_codec();
inline constexpr const char* kOssaImageCodecSymbol = "ossa_image_codec";
