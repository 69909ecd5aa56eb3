#include "assets/png_codec.hpp"

#include "assets/image_downscale.hpp"

#include <png.h>

#include <algorithm>
#include <csetjmp>
#include <cstdio>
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

/// libpng's read state and the file, freed on every path out of a scope.
struct RowReader {
  std::FILE* file = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  char message[200] = {};
  ~RowReader() {
    if (png != nullptr) png_destroy_read_struct(&png, info != nullptr ? &info : nullptr, nullptr);
    if (file != nullptr) std::fclose(file);
  }
};

void onPngError(png_structp png, png_const_charp message) {
  auto* r = static_cast<RowReader*>(png_get_error_ptr(png));
  std::snprintf(r->message, sizeof r->message, "%s", message != nullptr ? message : "libpng error");
  png_longjmp(png, 1);
}

void onPngWarning(png_structp, png_const_charp) {}

/// Asks libpng for RGBA8 rows, straight alpha, whatever the file stores.
void requestRgba8(png_structp png, png_infop info) {
  png_set_expand(png);  // palette -> RGB, grey below 8 bits -> 8, tRNS -> alpha
  if (png_get_bit_depth(png, info) == 16) png_set_scale_16(png);
  const png_byte type = png_get_color_type(png, info);
  if ((type & PNG_COLOR_MASK_COLOR) == 0) png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_read_update_info(png, info);
}

/// The Adam7 pass whose rows are fed to the filter: pass 7 (index 6: every odd
/// row, all columns), a regular half-height grid. The other passes are read and
/// discarded, so memory stays one row. (decodePng sends one-row images, which
/// have no pass 7, to the full-size path: a row is at most 1e6 pixels, libpng's limit.)
constexpr int kSampledPass = 6;

/// Reads every row of a non-interlaced image, or of every Adam7 pass, feeding
/// the sampled rows to `box`. false with r.message set on a libpng error.
bool streamRows(RowReader& r, std::vector<png_byte>& row, BoxDownscaler& box, bool interlaced) {
  const png_uint_32 w = png_get_image_width(r.png, r.info), h = png_get_image_height(r.png, r.info);
  if (setjmp(png_jmpbuf(r.png))) return false;
  if (!interlaced) {
    for (png_uint_32 y = 0; y < h; ++y) {
      png_read_row(r.png, row.data(), nullptr);
      box.addRow(row.data());
    }
    return true;
  }
  const int keep = kSampledPass;
  for (int pass = 0; pass <= keep; ++pass) {
    if (PNG_PASS_COLS(w, pass) == 0 || PNG_PASS_ROWS(h, pass) == 0) continue;
    for (png_uint_32 y = 0; y < PNG_PASS_ROWS(h, pass); ++y) {
      png_read_row(r.png, row.data(), nullptr);
      if (pass == keep) box.addRow(row.data());
    }
  }
  return true;
}

/// Opens `path` and reads its header: false with `f` set when it is no PNG.
bool openRows(const char* path, RowReader& r, CodecFailure& f) {
  r.file = std::fopen(path, "rb");
  if (r.file == nullptr) return fail(f, Errc::io, "cannot open image");
  r.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &r, onPngError, onPngWarning);
  if (r.png == nullptr) return fail(f, Errc::out_of_memory, "out of memory decoding image");
  r.info = png_create_info_struct(r.png);
  if (r.info == nullptr) return fail(f, Errc::out_of_memory, "out of memory decoding image");
  if (setjmp(png_jmpbuf(r.png))) return fail(f, Errc::parse, std::string("cannot decode image: ") + r.message);
  png_init_io(r.png, r.file);
  png_read_info(r.png, r.info);
  requestRgba8(r.png, r.info);
  return true;
}

/// Decodes row by row into a box-filtered image no larger than `max_size`:
/// the output plus one row is all that is held.
bool decodePngDownscaled(const char* path, int max_size, DecodedImage& out, CodecFailure& f) {
  RowReader r;
  if (!openRows(path, r, f)) return false;
  const auto w = static_cast<int>(png_get_image_width(r.png, r.info));
  const auto h = static_cast<int>(png_get_image_height(r.png, r.info));
  if (png_get_rowbytes(r.png, r.info) != static_cast<std::size_t>(w) * 4)
    return fail(f, Errc::invalid_data, "cannot decode image: unexpected row layout");
  const bool interlaced = png_get_interlace_type(r.png, r.info) != PNG_INTERLACE_NONE;
  const int src_h = interlaced ? static_cast<int>(PNG_PASS_ROWS(h, kSampledPass)) : h;
  const Extent to = fitWithin(w, h, max_size);
  try {
    std::vector<png_byte> row(static_cast<std::size_t>(w) * 4);
    BoxDownscaler box(w, src_h, to.width, to.height);
    if (!streamRows(r, row, box, interlaced)) return fail(f, Errc::parse, std::string("cannot decode image: ") + r.message);
    out.width = to.width;
    out.height = to.height;
    out.channels = 4;
    out.pixels = std::move(box.pixels());
  } catch (const std::bad_alloc&) {
    return fail(f, Errc::out_of_memory, "out of memory decoding image");
  }
  return true;
}

}  // namespace

bool hasPngSignature(std::string_view head) {
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  return head.size() >= 8 && std::memcmp(head.data(), kSignature, 8) == 0;
}

/// Reads `path`'s header into `image` (zeroed here) and checks its size against `max_pixels`.
bool beginPng(const char* path, std::uint64_t max_pixels, png_image& image, CodecFailure& f) {
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&image, path) == 0)
    return fail(f, Errc::parse, "cannot decode image: " + why(image, "not a PNG file"));
  return checkImageSize(image.width, image.height, 4, max_pixels, f);
}

bool decodePng(const char* path, std::uint64_t max_pixels, int max_size, DecodedImage& out, CodecFailure& f) {
  png_image image;
  ImageGuard guard{image};
  if (!beginPng(path, max_pixels, image, f)) return false;
  out.source_width = static_cast<int>(image.width);
  out.source_height = static_cast<int>(image.height);
  if (max_size > 0 && image.height >= 2 && std::max(image.width, image.height) > static_cast<std::uint32_t>(max_size))
    return decodePngDownscaled(path, max_size, out, f);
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

bool probePng(const char* path, std::uint64_t max_pixels, ImageHeader& out, CodecFailure& f) {
  png_image image;
  ImageGuard guard{image};
  if (!beginPng(path, max_pixels, image, f)) return false;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.channels = static_cast<int>(PNG_IMAGE_SAMPLE_CHANNELS(image.format));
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
