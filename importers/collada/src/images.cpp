// Images: <image> elements, their URIs resolved safely relative to the file
// (file://, percent-decoding, backslashes, case-insensitive fallback), decoded.
#include "collada_internal.hpp"

#include <algorithm>
#include <cctype>
#include <system_error>

#include "ossa/assets/file_uri.hpp"
#include "ossa/assets/image_io.hpp"

namespace ossa::collada {
namespace {

namespace fs = std::filesystem;

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

/// `rel` below `dir`, matching each component case-insensitively when the exact one is missing.
fs::path caseInsensitive(const fs::path& dir, const fs::path& rel) {
  fs::path cur = dir;
  std::error_code ec;
  for (const fs::path& part : rel) {
    fs::path exact = cur / part;
    if (fs::exists(exact, ec)) {
      cur = exact;
      continue;
    }
    bool found = false;
    for (fs::directory_iterator it(cur, ec), end; !ec && it != end; it.increment(ec)) {
      if (iequals(it->path().filename().string(), part.string())) {
        cur = it->path();
        found = true;
        break;
      }
    }
    if (!found) return dir / rel;
  }
  return cur;
}

/// Refuses `r.path` when a symbolic link on it leads out of the model's folder.
void refuseSymlinkEscape(const fs::path& dir, ResolvedUri& r) {
  std::error_code ec;
  if (r.path.empty() || !fs::exists(r.path, ec) || realPathInside(dir, r.path)) return;
  if (!r.refused) r.why = "leads out of the model's folder through a symbolic link";
  r.refused = true;
  r.path.clear();
}

/// The folder of a file ("." for a bare name).
fs::path folderOf(const fs::path& file) { return file.parent_path().empty() ? fs::path(".") : file.parent_path(); }

ResolvedUri resolveLexically(const Doc& doc, std::string uri) {
  ResolvedUri r;
  if (uri.rfind("file://", 0) == 0) {
    uri = uri.substr(7);
    if (uri.rfind("localhost/", 0) == 0) uri = uri.substr(9);
  }
  uri = percentDecode(uri);
  std::replace(uri.begin(), uri.end(), '\\', '/');
  if (uri.size() >= 3 && uri[0] == '/' && std::isalpha(static_cast<unsigned char>(uri[1])) && uri[2] == ':') uri = uri.substr(1);
  const bool drive = uri.size() >= 2 && std::isalpha(static_cast<unsigned char>(uri[0])) && uri[1] == ':';
  // Relative to the referring document's folder, and inside the model's folder
  // (an external document's references may climb back up to it).
  const fs::path dir = folderOf(doc.file), bound = folderOf(doc.top().file);
  fs::path rel = fs::path(uri).lexically_normal();
  const bool absolute = drive || (!uri.empty() && uri[0] == '/');
  std::error_code ec;
  const fs::path fromBound =
      fs::absolute(dir / rel, ec).lexically_normal().lexically_relative(fs::absolute(bound, ec).lexically_normal());
  const bool climbs = !absolute && (fromBound.empty() || *fromBound.begin() == "..");
  if (absolute || climbs) {
    if (doc.options->allow_outside_paths && !drive) {
      r.path = absolute ? rel : (dir / rel).lexically_normal();
      return r;
    }
    // Refused; the file of the same name beside the model is still safe to try.
    r.refused = true;
    r.why = absolute ? "is absolute" : "leaves the model's folder";
    fs::path name = fs::path(uri).filename();
    r.path = name.empty() ? fs::path() : caseInsensitive(dir, name);
    return r;
  }
  r.path = caseInsensitive(dir, rel);
  return r;
}

}  // namespace

ResolvedUri resolveUri(const Doc& doc, const std::string& uri) {
  ResolvedUri r = resolveLexically(doc, uri);
  if (doc.options->allow_outside_paths) return r;
  refuseSymlinkEscape(folderOf(doc.top().file), r);
  return r;
}

namespace {

std::string mib(std::uint64_t bytes) { return std::to_string((bytes + (1u << 19)) >> 20) + " MiB"; }

/// Decoded RGBA8 bytes of the images imported so far.
std::uint64_t decodedBytes(const ModelAsset& asset) {
  std::uint64_t total = 0;
  for (const ImageData& im : asset.images) total += im.decodedBytes();
  return total;
}

void warnOverBudget(Doc& doc, const ImageData& img, const std::string& what) {
  doc.warn("image '" + img.name + "'" + what + " is dropped: the textures of this file would pass the budget of " +
           mib(doc.options->max_texture_memory) + " (max_texture_memory); the material keeps its colour");
}

/// Decodes `path`, or without decode_images reads its header only, unless the
/// header declares alpha: the alpha mode (material.cpp, classifyAlpha) reads
/// the pixels, and inspect must report what an import that decodes reports.
Result<ImageData> readImage(const ImportOptions& o, const fs::path& path) {
  if (!o.decode_images) {
    const Result<ImageInfo> info = probeImage(path, o.max_image_pixels);
    if (info && (info->channels == 1 || info->channels == 3)) return loadImageHeader(path, o.max_image_pixels, o.max_texture_size);
  }
  return loadImage(path, o.max_image_pixels, o.max_texture_size);
}

/// Decodes `path` into `img` (found) or warns why the material keeps its colour:
/// undecodable, or past the import's budget of decoded texture memory (checked
/// before decoding when the budget is already spent, else once the size is known).
void decodeInto(Doc& doc, const fs::path& path, const ModelAsset& asset, ImageData& img) {
  const ImportOptions& o = *doc.options;
  std::error_code ec;
  const std::uintmax_t file_bytes = fs::file_size(path, ec);
  img.file_bytes = ec ? 0 : file_bytes;
  const std::uint64_t used = decodedBytes(asset);
  if (o.max_texture_memory > 0 && used >= o.max_texture_memory) return warnOverBudget(doc, img, "");
  auto loaded = readImage(o, path);
  if (!loaded) {
    doc.warn("image '" + img.name + "': " + loaded.error().str() + "; the material keeps its colour");
    return;
  }
  ImageData& d = *loaded;
  if (o.max_texture_memory > 0 && used + d.decodedBytes() > o.max_texture_memory)
    return warnOverBudget(doc, img, " (" + std::to_string(d.width) + "x" + std::to_string(d.height) + ", " + mib(d.decodedBytes()) + " decoded)");
  if ((d.width != d.source_width || d.height != d.source_height) && !o.texture_size_is_wanted)
    doc.warn("image '" + img.name + "' is " + std::to_string(d.source_width) + "x" + std::to_string(d.source_height) +
             ", downscaled to " + std::to_string(d.width) + "x" + std::to_string(d.height) + " (max_texture_size " +
             std::to_string(o.max_texture_size) + ")");
  img.width = d.width;
  img.height = d.height;
  img.source_width = d.source_width;
  img.source_height = d.source_height;
  img.rgba = std::move(d.rgba);
  img.header_only = d.header_only;
  img.found = true;
}

}  // namespace

std::string trimmedText(pugi::xml_node n) {
  std::string s = n.child_value();
  std::size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  std::size_t e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::int32_t imageFor(Doc& doc, pugi::xml_node image, ModelAsset& asset, ImageIndex& cache) {
  auto it = cache.find(image.internal_object());
  if (it != cache.end()) return it->second;
  ImageData img;
  img.name = attr(image, "id").value();
  pugi::xml_node init = image.child("init_from");
  img.uri = init.child("ref") ? trimmedText(init.child("ref")) : trimmedText(init);
  if (img.uri.empty()) {
    doc.warn("image '" + img.name + "' has no file name (<init_from>); the material keeps its colour");
  } else {
    ResolvedUri r = resolveUri(doc, img.uri);
    img.resolved = r.path;
    std::error_code ec;
    const bool exists = !r.path.empty() && fs::is_regular_file(r.path, ec);
    if (r.refused)
      doc.warn("image '" + img.name + "': the path '" + img.uri + "' " + r.why +
               " and is refused (pass allow_outside_paths to allow it)" +
               (exists ? "; the file of that name beside the model is used" : ""));
    if (!exists) {
      if (!r.refused) doc.warn("image '" + img.name + "': file '" + img.uri + "' not found; the material keeps its colour");
    } else if (doc.options->load_images) {
      decodeInto(doc, r.path, asset, img);
    }
  }
  auto index = static_cast<std::int32_t>(asset.images.size());
  asset.images.push_back(std::move(img));
  cache.emplace(image.internal_object(), index);
  return index;
}

}  // namespace ossa::collada
