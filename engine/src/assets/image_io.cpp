#include "ossa/assets/image_io.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <system_error>

#include "assets/image_codec.hpp"
#include "assets/image_downscale.hpp"
#include "assets/jpeg_codec.hpp"
#include "assets/png_codec.hpp"

namespace ossa {
namespace {

Error fileError(Errc code, std::string message, const std::filesystem::path& path) {
  Error e = makeError(code, std::move(message));
  e.file = path.string();
  return e;
}

/// Checks that `path` may be replaced and that its folder exists.
Status checkTarget(const std::filesystem::path& path) {
  if (path.empty() || path.filename().empty()) return fileError(Errc::invalid_argument, "empty output file name", path);
  std::error_code ec;
  const auto st = std::filesystem::symlink_status(path, ec);
  if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
    return fileError(Errc::invalid_argument, "refusing to replace something that is not a regular file", path);
  const std::filesystem::path parent = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(parent, ec)) return fileError(Errc::io, "the output folder does not exist", path);
  return {};
}

/// "<path>.tmp-<pid>-<random>", beside `path`.
std::filesystem::path tempPath(const std::filesystem::path& path) {
  std::random_device rd;
  const unsigned long long r = (static_cast<unsigned long long>(rd()) << 32) ^ rd();
  char suffix[64];
  std::snprintf(suffix, sizeof suffix, ".tmp-%ld-%016llx", static_cast<long>(getpid()), r);
  std::filesystem::path tmp = path;
  tmp += suffix;
  return tmp;
}

void removeQuietly(const std::filesystem::path& p) {
  std::error_code ec;
  std::filesystem::remove(p, ec);
}

/// Renames `tmp` over `path`; removes `tmp` on failure.
Status commit(const std::filesystem::path& tmp, const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    removeQuietly(tmp);
    return fileError(Errc::io, "cannot rename the temporary file into place: " + ec.message(), path);
  }
  return {};
}

/// The codec module, loaded once per process (a failure is remembered too).
struct LoadedCodec {
  const detail::ImageCodec* codec = nullptr;
  std::filesystem::path path;
  std::string error;  ///< why no module could be loaded
};

/// Tries each candidate in order; the first that loads and has our ABI wins.
LoadedCodec loadCodec() {
  LoadedCodec out;
  std::string tried;  // " path: why; path: why"
  auto refuse = [&tried](const std::filesystem::path& candidate, const std::string& why) {
    tried += (tried.empty() ? " " : "; ") + candidate.string() + ": " + why;
  };
  for (const auto& candidate : imageCodecSearchPath()) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(candidate, ec)) {
      refuse(candidate, "not found");
      continue;
    }
    // Never closed: the codec's pointers must outlive every caller.
    void* handle = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* why = dlerror();
      refuse(candidate, why != nullptr ? why : "dlopen failed");
      continue;
    }
    using Entry = const detail::ImageCodec* (*)();
    auto entry = reinterpret_cast<Entry>(dlsym(handle, kOssaImageCodecSymbol));
    const detail::ImageCodec* codec = entry != nullptr ? entry() : nullptr;
    if (codec == nullptr || codec->abi != detail::kImageCodecAbi || codec->decode == nullptr || codec->probe == nullptr ||
        codec->decode_float == nullptr) {
      refuse(candidate, "not an Ossa image codec of ABI " + std::to_string(detail::kImageCodecAbi));
      dlclose(handle);
      continue;
    }
    out.codec = codec;
    out.path = candidate;
    return out;
  }
  out.error = "the image codec module " OSSA_IMAGE_MODULE_NAME " could not be loaded (set OSSA_IMAGE_MODULE to its path); tried" + tried;
  return out;
}

const LoadedCodec& codecModule() {
  static const LoadedCodec loaded = loadCodec();
  return loaded;
}

Error codecError(const detail::CodecFailure& f, const std::filesystem::path& path) {
  return fileError(f.code, f.message, path);
}

}  // namespace

namespace {
/// The module chosen by the program (setImageCodecModule); empty: search.
std::filesystem::path& chosenModule() {
  static std::filesystem::path chosen;
  return chosen;
}
}  // namespace

void setImageCodecModule(std::filesystem::path module) { chosenModule() = std::move(module); }

std::vector<std::filesystem::path> imageCodecSearchPath() {
  std::vector<std::filesystem::path> paths;
  if (!chosenModule().empty()) {
    paths.push_back(chosenModule());
    return paths;  // an explicit choice: nothing else is tried
  }
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec && exe.has_parent_path()) {
    paths.push_back(exe.parent_path() / OSSA_IMAGE_MODULE_NAME);
    paths.push_back((exe.parent_path() / OSSA_IMAGE_MODULE_FROM_BINDIR / OSSA_IMAGE_MODULE_NAME).lexically_normal());
  }
  paths.emplace_back(OSSA_IMAGE_MODULE_INSTALLED);
  paths.emplace_back(OSSA_IMAGE_MODULE_BUILT);
  // One entry per file, first occurrence kept.
  std::vector<std::filesystem::path> unique;
  for (auto& p : paths)
    if (std::find(unique.begin(), unique.end(), p) == unique.end()) unique.push_back(std::move(p));
  return unique;
}

Result<std::string> imageCodecInfo() {
  const LoadedCodec& m = codecModule();
  if (m.codec == nullptr) return makeError(Errc::not_found, m.error);
  return std::string(m.codec->name) + " (" + m.path.string() + ")";
}

/// Box-filters RGBA8 `img` down so that no side exceeds `max_size` (for codecs
/// that cannot shrink while they decode).
void shrinkToFit(ImageData& img, int max_size) {
  const detail::Extent to = detail::fitWithin(img.width, img.height, max_size);
  if (to.width == img.width && to.height == img.height) return;
  detail::BoxDownscaler box(img.width, img.height, to.width, to.height);
  for (int y = 0; y < img.height; ++y) box.addRow(&img.rgba[static_cast<std::size_t>(y) * img.width * 4]);
  img.rgba = std::move(box.pixels());
  img.width = to.width;
  img.height = to.height;
}

namespace {

/// Which codec reads a file, from its first bytes.
enum class Codec { png, jpeg, module };

/// Checks that `path` is a non-empty regular file and picks its codec.
Result<Codec> codecFor(const std::filesystem::path& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) return fileError(Errc::io, "no such file", path);
  if (std::filesystem::is_directory(st)) return fileError(Errc::io, "is a directory", path);
  if (!std::filesystem::is_regular_file(st)) return fileError(Errc::io, "not a regular file", path);
  if (std::filesystem::file_size(path, ec) == 0 && !ec) return fileError(Errc::parse, "empty file", path);
  char head[8] = {};
  {
    std::ifstream in(path, std::ios::binary);
    in.read(head, sizeof head);
  }
  const std::string_view h(head, sizeof head);
  if (detail::hasPngSignature(h)) return Codec::png;
  if (detail::hasJpegSignature(h)) return Codec::jpeg;
  return Codec::module;
}

/// Decodes `path` with `codec`: false with `failure` set (also when the module
/// is needed and cannot be loaded).
bool decodeWith(Codec codec, const std::filesystem::path& path, std::uint64_t max_pixels, int max_size,
                detail::DecodedImage& src, detail::CodecFailure& failure) {
  if (codec == Codec::png) return detail::decodePng(path.c_str(), max_pixels, max_size, src, failure);
  if (codec == Codec::jpeg) return detail::decodeJpeg({path.c_str()}, max_pixels, max_size, src, failure);
  const LoadedCodec& m = codecModule();
  if (m.codec == nullptr) return detail::fail(failure, Errc::not_found, "cannot decode image: " + m.error);
  return m.codec->decode(path.c_str(), max_pixels, max_size, src, failure);
}

/// `src` (1 to 4 channels) into RGBA8: grey and RGB expanded, alpha 255 when absent.
std::vector<std::uint8_t> toRgba(detail::DecodedImage& src) {
  const int nc = src.channels;
  if (nc == 4) return std::move(src.pixels);  // PNG and JPEG always, other files often
  const std::size_t pixels = static_cast<std::size_t>(src.width) * static_cast<std::size_t>(src.height);
  std::vector<std::uint8_t> rgba(pixels * 4);
  for (std::size_t p = 0; p < pixels; ++p) {
    const std::uint8_t* s = &src.pixels[p * static_cast<std::size_t>(nc)];
    std::uint8_t* d = &rgba[p * 4];
    if (nc <= 2) {  // grey, grey + alpha
      d[0] = d[1] = d[2] = s[0];
      d[3] = nc == 2 ? s[1] : 255;
    } else {
      d[0] = s[0];
      d[1] = s[1];
      d[2] = s[2];
      d[3] = nc >= 4 ? s[3] : 255;
    }
  }
  return rgba;
}

/// An ImageData for `path` without pixels: names and the file's size.
ImageData describeFile(const std::filesystem::path& path) {
  ImageData img;
  img.resolved = path;
  img.uri = path.string();
  img.name = path.stem().string();
  std::error_code ec;
  const std::uintmax_t file_bytes = std::filesystem::file_size(path, ec);
  img.file_bytes = ec ? 0 : file_bytes;
  return img;
}

}  // namespace

Result<ImageData> loadImage(const std::filesystem::path& path, std::uint64_t max_pixels, int max_size) {
  try {
    const Result<Codec> codec_r = codecFor(path);
    if (!codec_r) return codec_r.error();
    const Codec codec = *codec_r;
    detail::DecodedImage src;
    detail::CodecFailure failure;
    if (!decodeWith(codec, path, max_pixels, max_size, src, failure)) return codecError(failure, path);
    const int w = src.width, h = src.height, nc = src.channels;
    const std::uint64_t pixels = static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h);
    if (w <= 0 || h <= 0 || nc <= 0 || nc > 4 || pixels > max_pixels ||
        src.pixels.size() != static_cast<std::size_t>(pixels) * static_cast<std::size_t>(nc))
      return fileError(Errc::invalid_data, "the image codec returned an inconsistent image", path);

    ImageData img = describeFile(path);
    img.width = w;
    img.height = h;
    img.source_width = src.source_width > 0 ? src.source_width : w;
    img.source_height = src.source_height > 0 ? src.source_height : h;
    img.rgba = toRgba(src);
    shrinkToFit(img, max_size);  // what a codec could not shrink while decoding (tiled files)
    img.found = true;
    return img;
  } catch (const std::bad_alloc&) {
    return fileError(Errc::out_of_memory, "out of memory decoding image", path);
  } catch (const std::exception& e) {
    return fileError(Errc::io, std::string("cannot read image: ") + e.what(), path);
  }
}

Result<FloatImageData> loadImageFloat(const std::filesystem::path& path, std::uint64_t max_pixels) {
  try {
    const Result<Codec> codec = codecFor(path);
    if (!codec) return codec.error();
    if (*codec != Codec::module) return fileError(Errc::unsupported, "not a floating-point image (PNG and JPEG are 8-bit)", path);
    const LoadedCodec& m = codecModule();
    if (m.codec == nullptr) return fileError(Errc::not_found, "cannot decode image: " + m.error, path);
    detail::DecodedFloatImage src;
    detail::CodecFailure failure;
    if (!m.codec->decode_float(path.c_str(), max_pixels, src, failure)) return codecError(failure, path);
    if (src.width <= 0 || src.height <= 0 || src.channels <= 0 ||
        src.pixels.size() != std::size_t(src.width) * std::size_t(src.height) * std::size_t(src.channels))
      return fileError(Errc::invalid_data, "the image codec returned an inconsistent image", path);
    return FloatImageData{src.width, src.height, src.channels, std::move(src.pixels)};
  } catch (const std::bad_alloc&) {
    return fileError(Errc::out_of_memory, "out of memory decoding image", path);
  }
}

Result<ImageInfo> probeImage(const std::filesystem::path& path, std::uint64_t max_pixels) {
  try {
    const Result<Codec> codec_r = codecFor(path);
    if (!codec_r) return codec_r.error();
    const Codec codec = *codec_r;
    detail::ImageHeader header;
    detail::CodecFailure failure;
    bool ok = false;
    if (codec == Codec::png) {
      ok = detail::probePng(path.c_str(), max_pixels, header, failure);
    } else if (codec == Codec::jpeg) {
      ok = detail::probeJpeg({path.c_str()}, max_pixels, header, failure);
    } else {
      const LoadedCodec& m = codecModule();
      if (m.codec == nullptr) return fileError(Errc::not_found, "cannot decode image: " + m.error, path);
      ok = m.codec->probe(path.c_str(), max_pixels, header, failure);
    }
    if (!ok) return codecError(failure, path);
    return ImageInfo{header.width, header.height, header.channels};
  } catch (const std::exception& e) {
    return fileError(Errc::io, std::string("cannot read image: ") + e.what(), path);
  }
}

Result<ImageData> loadImageHeader(const std::filesystem::path& path, std::uint64_t max_pixels, int max_size) {
  const Result<ImageInfo> probed = probeImage(path, max_pixels);
  if (!probed) return probed.error();
  const ImageInfo& info = *probed;
  const detail::Extent to = detail::fitWithin(info.width, info.height, max_size);
  ImageData img = describeFile(path);
  img.width = to.width;
  img.height = to.height;
  img.source_width = info.width;
  img.source_height = info.height;
  img.header_only = true;
  img.found = true;
  return img;
}

Status writePng(const std::filesystem::path& path, int width, int height, std::span<const std::uint8_t> rgba) {
  if (width <= 0 || height <= 0)
    return fileError(Errc::invalid_argument, "image size " + std::to_string(width) + "x" + std::to_string(height) + " is not positive", path);
  const std::size_t need = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4;
  if (rgba.size() != need)
    return fileError(Errc::invalid_argument,
                     std::to_string(rgba.size()) + " bytes given, " + std::to_string(need) + " expected for " +
                         std::to_string(width) + "x" + std::to_string(height) + " RGBA8",
                     path);
  OSSA_TRY(checkTarget(path));
  const std::filesystem::path tmp = tempPath(path);
  detail::CodecFailure failure;
  if (!detail::encodePng(tmp.c_str(), width, height, rgba.data(), failure)) {
    removeQuietly(tmp);
    return codecError(failure, path);
  }
  return commit(tmp, path);
}

Status writeFileAtomic(const std::filesystem::path& path, std::string_view bytes) {
  OSSA_TRY(checkTarget(path));
  const std::filesystem::path tmp = tempPath(path);
  {
    std::FILE* f = std::fopen(tmp.c_str(), "wbx");
    if (f == nullptr) return fileError(Errc::io, "cannot create the temporary file " + tmp.filename().string(), path);
    const bool wrote = bytes.empty() || std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    const bool flushed = std::fflush(f) == 0 && fsync(fileno(f)) == 0;
    const bool closed = std::fclose(f) == 0;
    if (!wrote || !flushed || !closed) {
      removeQuietly(tmp);
      return fileError(Errc::io, "write failed", path);
    }
  }
  return commit(tmp, path);
}

}  // namespace ossa
