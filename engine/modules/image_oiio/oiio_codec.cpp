// ossa_image_oiio.so: the engine's image codec on OpenImageIO (see
// engine/src/assets/image_codec.hpp). Loaded by image_io.cpp on first use.
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/oiioversion.h>

#include <new>
#include <string>

#include "assets/image_codec.hpp"

namespace {

using ossa::Errc;
using ossa::detail::CodecFailure;
using ossa::detail::DecodedImage;
using ossa::detail::fail;

std::string oiioError(const std::string& fallback) {
  std::string e = OIIO::geterror();
  return e.empty() ? fallback : e;
}

bool decode(const char* path, std::uint64_t max_pixels, DecodedImage& out, CodecFailure& f) {
  try {
    // Keep alpha as the file stores it (PNG: unassociated); OIIO premultiplies by default.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, &config);
    if (!in) return fail(f, Errc::parse, "cannot decode image: " + oiioError("unknown format"));
    const OIIO::ImageSpec& spec = in->spec();
    if (!ossa::detail::checkImageSize(spec.width, spec.height, spec.nchannels, max_pixels, f)) return false;
    const std::uint64_t pixels = static_cast<std::uint64_t>(spec.width) * static_cast<std::uint64_t>(spec.height);
    out.width = spec.width;
    out.height = spec.height;
    out.channels = spec.nchannels;
    out.pixels.resize(static_cast<std::size_t>(pixels) * static_cast<std::size_t>(spec.nchannels));
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, out.pixels.data())) {
      std::string why = in->geterror();
      if (why.empty()) why = oiioError("read failed");
      return fail(f, Errc::parse, "cannot decode image: " + why);
    }
    in->close();
    return true;
  } catch (const std::bad_alloc&) {
    return fail(f, Errc::out_of_memory, "out of memory decoding image");
  } catch (const std::exception& e) {
    return fail(f, Errc::io, std::string("cannot read image: ") + e.what());
  }
}

const ossa::detail::ImageCodec kCodec{ossa::detail::kImageCodecAbi, "OpenImageIO " OIIO_VERSION_STRING, &decode};

}  // namespace

extern "C" __attribute__((visibility("default"))) const ossa::detail::ImageCodec* ossa_image_codec() { return &kCodec; }
