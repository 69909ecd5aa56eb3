// ossa_image_oiio.so: the engine's image codec on OpenImageIO (see
// engine/src/assets/image_codec.hpp). Loaded by image_io.cpp on first use.
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/oiioversion.h>

#include <algorithm>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "assets/image_codec.hpp"
#include "assets/image_downscale.hpp"

namespace {

using ossa::Errc;
using ossa::detail::CodecFailure;
using ossa::detail::DecodedImage;
using ossa::detail::fail;

std::string oiioError(const std::string& fallback) {
  std::string e = OIIO::geterror();
  return e.empty() ? fallback : e;
}

/// One row of `channels` per pixel into RGBA8 (grey expanded, alpha 255 when absent).
void toRgba(const std::uint8_t* src, int width, int channels, std::uint8_t* dst) {
  for (int x = 0; x < width; ++x, src += channels, dst += 4) {
    const bool grey = channels <= 2;
    dst[0] = src[0];
    dst[1] = grey ? src[0] : src[1];
    dst[2] = grey ? src[0] : src[2];
    dst[3] = channels == 2 ? src[1] : channels >= 4 ? src[3] : 255;
  }
}

std::string readError(OIIO::ImageInput& in) {
  std::string why = in.geterror();
  return "cannot decode image: " + (why.empty() ? oiioError("read failed") : why);
}

/// Reads a scanline file row by row into a box filter no larger than `max_size`:
/// only the output and a row are held here (some readers buffer the file themselves).
bool decodeDownscaled(OIIO::ImageInput& in, int max_size, DecodedImage& out, CodecFailure& f) {
  const OIIO::ImageSpec& spec = in.spec();
  const ossa::detail::Extent to = ossa::detail::fitWithin(spec.width, spec.height, max_size);
  ossa::detail::BoxDownscaler box(spec.width, spec.height, to.width, to.height);
  std::vector<std::uint8_t> row(static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.nchannels));
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(spec.width) * 4);
  for (int y = 0; y < spec.height; ++y) {
    if (!in.read_scanline(spec.y + y, spec.z, OIIO::TypeDesc::UINT8, row.data())) return fail(f, Errc::parse, readError(in));
    toRgba(row.data(), spec.width, spec.nchannels, rgba.data());
    box.addRow(rgba.data());
  }
  out.width = to.width;
  out.height = to.height;
  out.channels = 4;
  out.pixels = std::move(box.pixels());
  return true;
}

/// Opens `path` (which reads its header, not its pixels) and checks its size against
/// `max_pixels`; null with `f` set on failure. Alpha stays as the file stores it (PNG:
/// unassociated); OIIO premultiplies by default.
std::unique_ptr<OIIO::ImageInput> openChecked(const char* path, std::uint64_t max_pixels, CodecFailure& f) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) {
    fail(f, Errc::parse, "cannot decode image: " + oiioError("unknown format"));
    return nullptr;
  }
  const OIIO::ImageSpec& spec = in->spec();
  if (!ossa::detail::checkImageSize(spec.width, spec.height, spec.nchannels, max_pixels, f)) return nullptr;
  return in;
}

/// `work()`, with OpenImageIO's exceptions turned into failures in `f`.
template <class Work>
bool guarded(CodecFailure& f, Work&& work) {
  try {
    return work();
  } catch (const std::bad_alloc&) {
    return fail(f, Errc::out_of_memory, "out of memory decoding image");
  } catch (const std::exception& e) {
    return fail(f, Errc::io, std::string("cannot read image: ") + e.what());
  }
}

/// Reads every pixel of `in` as `type` into `out` (its width, height, channels and pixels).
template <class Decoded>
bool readWhole(OIIO::ImageInput& in, OIIO::TypeDesc type, Decoded& out, CodecFailure& f) {
  const OIIO::ImageSpec& spec = in.spec();
  out.width = spec.width;
  out.height = spec.height;
  out.channels = spec.nchannels;
  out.pixels.resize(std::size_t(spec.width) * std::size_t(spec.height) * std::size_t(spec.nchannels));
  if (!in.read_image(0, 0, 0, spec.nchannels, type, out.pixels.data())) return fail(f, Errc::parse, readError(in));
  in.close();
  return true;
}

bool decode(const char* path, std::uint64_t max_pixels, int max_size, DecodedImage& out, CodecFailure& f) {
  return guarded(f, [&] {
    auto in = openChecked(path, max_pixels, f);
    if (!in) return false;
    const OIIO::ImageSpec& spec = in->spec();
    out.source_width = spec.width;
    out.source_height = spec.height;
    // Tiled files (and deep ones) are read whole; image_io.cpp shrinks them after.
    if (max_size > 0 && std::max(spec.width, spec.height) > max_size && spec.tile_width == 0 && !spec.deep)
      return decodeDownscaled(*in, max_size, out, f);
    return readWhole(*in, OIIO::TypeDesc::UINT8, out, f);
  });
}

/// Opens `path` (which reads its header, not its pixels) and reports the spec.
bool probe(const char* path, std::uint64_t max_pixels, ossa::detail::ImageHeader& out, CodecFailure& f) {
  return guarded(f, [&] {
    auto in = openChecked(path, max_pixels, f);
    if (!in) return false;
    const OIIO::ImageSpec& spec = in->spec();
    out.width = spec.width;
    out.height = spec.height;
    out.channels = std::min(spec.nchannels, 4);
    in->close();
    return true;
  });
}

bool decodeFloat(const char* path, std::uint64_t max_pixels, ossa::detail::DecodedFloatImage& out, CodecFailure& f) {
  return guarded(f, [&] {
    auto in = openChecked(path, max_pixels, f);
    if (!in) return false;
    return readWhole(*in, OIIO::TypeDesc::FLOAT, out, f);
  });
}

const ossa::detail::ImageCodec kCodec{ossa::detail::kImageCodecAbi, "OpenImageIO " OIIO_VERSION_STRING, &decode, &probe,
                                      &decodeFloat};

}  // namespace

extern "C" __attribute__((visibility("default"))) const ossa::detail::ImageCodec* ossa_image_codec() { return &kCodec; }
