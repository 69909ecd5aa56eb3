#include "assets/png_codec.hpp"

#include <png.h>

#include <cstring>
#include <limits>
#include <new>
#include <string>

namespace ossa::detail {
namespace {

std::string why(const png_image& image, const char* fallback) {
  return image.message[0] != '\0' ? std::string(image.message) : std::string(fallback);
}

/// Frees libpng's state for `image` on every path out of a scope.
struct ImageGuard {
  png_image& image;
  ~ImageGuard() { png_image_free(&image); }
};

}  // namespace

bool hasPngSignature(std::string_view head) {
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  return head.size() >= 8 && std::memcmp(head.data(), kSignature, 8) == 0;
}

bool decodePng(const char* path, std::uint64_t max_pixels, DecodedImage& out, CodecFailure& f) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  ImageGuard guard{image};
  if (png_image_begin_read_from_file(&image, path) == 0)
    return fail(f, Errc::parse, "cannot decode image: " + why(image, "not a PNG file"));
  if (!checkImageSize(image.width, image.height, 4, max_pixels, f)) return false;
  const std::uint64_t pixels = static_cast<std::uint64_t>(image.width) * image.height;
  if (image.width > static_cast<std::uint32_t>(std::numeric_limits<png_int_32>::max() / 4))
    return fail(f, Errc::invalid_data, "image is " + std::to_string(image.width) + " pixels wide, too wide to decode");
  image.format = PNG_FORMAT_RGBA;
  try {
    out.pixels.resize(static_cast<std::size_t>(pixels) * 4);
  } catch (const std::bad_alloc&) {
    return fail(f, Errc::out_of_memory, "out of memory decoding image");
  }
  if (png_image_finish_read(&image, nullptr, out.pixels.data(), 0, nullptr) == 0)
    return fail(f, Errc::parse, "cannot decode image: " + why(image, "read failed"));
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.channels = 4;
  return true;
}

bool encodePng(const char* path, int width, int height, const std::uint8_t* rgba, CodecFailure& f) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_RGBA;
  ImageGuard guard{image};
  if (png_image_write_to_file(&image, path, 0, rgba, 0, nullptr) == 0)
    return fail(f, Errc::io, "cannot write image: " + why(image, "write failed"));
  return true;
}

}  // namespace ossa::detail
