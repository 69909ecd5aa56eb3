#include "ossa/assets/image_io.hpp"

#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <system_error>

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

std::string oiioError(const std::string& fallback) {
  std::string e = OIIO::geterror();
  return e.empty() ? fallback : e;
}

}  // namespace

Result<ImageData> loadImage(const std::filesystem::path& path, std::uint64_t max_pixels) {
  try {
    std::error_code ec;
    const auto st = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(st)) return fileError(Errc::io, "no such file", path);
    if (std::filesystem::is_directory(st)) return fileError(Errc::io, "is a directory", path);
    if (!std::filesystem::is_regular_file(st)) return fileError(Errc::io, "not a regular file", path);
    if (std::filesystem::file_size(path, ec) == 0 && !ec) return fileError(Errc::parse, "empty file", path);

    // Keep alpha as the file stores it (PNG: unassociated); OIIO premultiplies by default.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path.string(), &config);
    if (!in) return fileError(Errc::parse, "cannot decode image: " + oiioError("unknown format"), path);
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
      return fileError(Errc::invalid_data,
                       "image has invalid size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                           " with " + std::to_string(spec.nchannels) + " channels",
                       path);
    const std::uint64_t pixels = static_cast<std::uint64_t>(spec.width) * static_cast<std::uint64_t>(spec.height);
    if (pixels > max_pixels)
      return fileError(Errc::invalid_data,
                       "image is " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + " (" +
                           std::to_string(pixels) + " pixels), over the limit of " + std::to_string(max_pixels),
                       path);
    const int w = spec.width, h = spec.height, nc = spec.nchannels;
    std::vector<std::uint8_t> src(static_cast<std::size_t>(pixels) * static_cast<std::size_t>(nc));
    if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::UINT8, src.data())) {
      std::string why = in->geterror();
      if (why.empty()) why = oiioError("read failed");
      return fileError(Errc::parse, "cannot decode image: " + why, path);
    }
    in->close();

    ImageData img;
    img.resolved = path;
    img.uri = path.string();
    img.name = path.stem().string();
    img.width = w;
    img.height = h;
    img.rgba.resize(static_cast<std::size_t>(pixels) * 4);
    for (std::size_t p = 0; p < pixels; ++p) {
      const std::uint8_t* s = &src[p * static_cast<std::size_t>(nc)];
      std::uint8_t* d = &img.rgba[p * 4];
      if (nc == 1) {
        d[0] = d[1] = d[2] = s[0];
        d[3] = 255;
      } else if (nc == 2) {  // grey + alpha
        d[0] = d[1] = d[2] = s[0];
        d[3] = s[1];
      } else {
        d[0] = s[0];
        d[1] = s[1];
        d[2] = s[2];
        d[3] = nc >= 4 ? s[3] : 255;
      }
    }
    img.found = true;
    return img;
  } catch (const std::bad_alloc&) {
    return fileError(Errc::out_of_memory, "out of memory decoding image", path);
  } catch (const std::exception& e) {
    return fileError(Errc::io, std::string("cannot read image: ") + e.what(), path);
  }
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
  try {
    // The temporary name does not end in .png, so name the format explicitly.
    auto out = OIIO::ImageOutput::create("png");
    if (!out) return fileError(Errc::io, "no PNG writer: " + oiioError("OpenImageIO has no png plugin"), path);
    OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:UnassociatedAlpha", 1);  // the pixels are straight alpha: write them unchanged
    if (!out->open(tmp.string(), spec)) {
      std::string why = out->geterror();
      removeQuietly(tmp);
      return fileError(Errc::io, "cannot write image: " + why, path);
    }
    const bool wrote = out->write_image(OIIO::TypeDesc::UINT8, rgba.data());
    std::string why = wrote ? std::string() : out->geterror();
    const bool closed = out->close();
    if (!wrote || !closed) {
      if (why.empty()) why = out->geterror();
      out.reset();
      removeQuietly(tmp);
      return fileError(Errc::io, "cannot write image: " + why, path);
    }
    out.reset();
  } catch (const std::exception& e) {
    removeQuietly(tmp);
    return fileError(Errc::io, std::string("cannot write image: ") + e.what(), path);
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
