// images[]: files beside the model (refused when they leave its folder),
// data URIs and bufferViews, all decoded through Ossa's own codecs
// (image_io.hpp) with the import's pixel, size and memory limits.
#include <sys/mman.h>
#include <unistd.h>

#include <system_error>

#include "gltf_internal.hpp"
#include "ossa/assets/image_io.hpp"

namespace ossa::gltf {
namespace {

namespace fs = std::filesystem;

std::string mib(std::uint64_t bytes) { return std::to_string((bytes + (1u << 19)) >> 20) + " MiB"; }

/// Decodes `path` (or, without decode_images, reads its header: ImageData::header_only).
Result<ImageData> readImage(const Doc& doc, const fs::path& path) {
  const ImportOptions& o = *doc.options;
  return o.decode_images ? loadImage(path, o.max_image_pixels, o.max_texture_size)
                         : loadImageHeader(path, o.max_image_pixels, o.max_texture_size);
}

/// Decodes bytes held in memory: the codecs read paths, so the bytes go into an
/// anonymous in-memory file (memfd) and are decoded through its /proc path; no
/// file is written to disk.
Result<ImageData> decodeBytes(const Doc& doc, const std::vector<std::uint8_t>& bytes) {
  const int fd = memfd_create("ossa-gltf-image", MFD_CLOEXEC);
  if (fd < 0) return makeError(Errc::io, "cannot hold an embedded image in memory");
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  Result<ImageData> r = done == bytes.size()
                            ? readImage(doc, "/proc/self/fd/" + std::to_string(fd))
                            : Result<ImageData>(makeError(Errc::io, "cannot hold an embedded image in memory"));
  ::close(fd);
  return r;
}

std::vector<std::uint8_t> viewBytes(const Doc& doc, const json& image, const Ptr& at) {
  const json& views = topArray(doc, "bufferViews");
  const auto vi = static_cast<std::size_t>(indexOf(doc, image, at, "bufferView", views.size(), "bufferView"));
  const Ptr vp = Ptr{} / "bufferViews" / vi;
  const auto b = static_cast<std::size_t>(indexOf(doc, views[vi], vp, "buffer", doc.buffers.size(), "buffer"));
  const std::uint64_t off = uintOf(doc, views[vi], vp, "byteOffset", 0), len = uintOf(doc, views[vi], vp, "byteLength", 0);
  if (off > doc.buffers[b].byte_length || len > doc.buffers[b].byte_length - off)
    fail(doc, at / "bufferView", "bufferView " + std::to_string(vi) + " reads past the end of buffer " + std::to_string(b));
  const auto* p = doc.buffers[b].data + off;
  return {p, p + len};
}

/// Reads image `i` into `img` (found) or says why not (empty: nothing to say).
std::string decodeImage(Doc& doc, const json& image, const Ptr& at, ImageData& img) {
  Result<ImageData> r = makeError(Errc::io, "");
  std::string mime;
  std::string_view payload;
  bool base64 = false;
  if (image.contains("bufferView")) {
    if (!doc.options->load_images) return {};
    r = decodeBytes(doc, viewBytes(doc, image, at));
  } else if (img.uri.empty()) {
    return "has neither uri nor bufferView";
  } else if (splitDataUri(img.uri, mime, payload, base64)) {
    if (!base64) return "is a data URI that is not base64";
    if (!doc.options->load_images) return {};
    r = decodeBytes(doc, decodeBase64(doc, at / "uri", payload));
  } else {
    const ResolvedUri u = resolveUri(doc, img.uri);
    img.resolved = u.path;
    if (u.refused) return "'" + img.uri + "' " + u.why + " (allow_outside_paths is off)";
    if (!doc.options->load_images) return {};
    r = readImage(doc, u.path);
  }
  if (!r) return "cannot be decoded: " + r.error().message;
  const fs::path resolved = img.resolved;
  ImageData d = std::move(r.value());
  d.name = img.name;
  d.uri = img.uri;
  d.resolved = resolved;
  d.found = true;
  img = std::move(d);
  return {};
}

}  // namespace

void readImages(Doc& doc) {
  const json& images = topArray(doc, "images");
  std::uint64_t used = 0;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const Ptr at = Ptr{} / "images" / i;
    ImageData img;
    img.name = stringOf(doc, images[i], at, "name", "image" + std::to_string(i));
    const std::string uri = stringOf(doc, images[i], at, "uri");
    img.uri = uri;
    const std::string why = decodeImage(doc, images[i], at, img);
    if (uri.starts_with("data:")) img.uri = "data:";  // not the whole payload, for inspect
    if (!why.empty()) doc.warn(at.str() + ": image '" + img.name + "' " + why + "; the material keeps its colour");
    const std::uint64_t budget = doc.options->max_texture_memory;
    if (img.found && budget && used + img.decodedBytes() > budget) {
      doc.warn("image '" + img.name + "' is dropped: the textures of this file would pass the budget of " + mib(budget) +
               " (max_texture_memory); the material keeps its colour");
      img.found = false;
      img.rgba.clear();
      img.width = img.height = 0;
      img.header_only = false;
    }
    used += img.decodedBytes();
    doc.asset->images.push_back(std::move(img));
    checkDeadline(doc);
  }
}

}  // namespace ossa::gltf
