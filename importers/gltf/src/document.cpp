// The file: .glb container chunks, the JSON text (json_value.hpp, nesting
// bounded), asset.version, extensions, and buffers (data URIs, files beside
// the model, the GLB BIN chunk).
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <memory>
#include <system_error>

#include "gltf_internal.hpp"
#include "ossa/assets/file_uri.hpp"

namespace ossa::gltf {
namespace {

namespace fs = std::filesystem;

constexpr std::uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr std::uint32_t kChunkJson = 0x4E4F534A;
constexpr std::uint32_t kChunkBin = 0x004E4942;
constexpr int kMaxNesting = 64;  // deeper JSON is refused by the parser, which recurses no further

/// A regular file's bytes, read with one open, one fstat and one read (no stream
/// layer, no zero-fill first); nullptr when it cannot be opened or read whole
/// (a file that shrinks while it is read is that error too).
template <class Byte>
std::unique_ptr<Byte[]> readWhole(const fs::path& path, std::size_t& size) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return nullptr;
  struct stat st {};
  std::unique_ptr<Byte[]> bytes;
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode)) {
    size = static_cast<std::size_t>(st.st_size);
    bytes = std::make_unique_for_overwrite<Byte[]>(size);
    std::size_t done = 0;
    while (done < size) {
      const ssize_t n = ::read(fd, bytes.get() + done, size - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      done += static_cast<std::size_t>(n);
    }
    if (done != size) bytes.reset();
  }
  ::close(fd);
  return bytes;
}

void readFile(Doc& doc) {
  if (!fs::exists(doc.file)) fail(doc, {}, "cannot open the file", Errc::io);
  doc.file_bytes = readWhole<char>(doc.file, doc.file_size);
  if (!doc.file_bytes) fail(doc, {}, "cannot read the file", Errc::io);
}

std::uint32_t u32At(std::string_view s, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}

/// Splits a .glb into its JSON text and BIN chunk, checking every length.
std::string_view splitGlb(Doc& doc, std::string_view file) {
  if (file.size() < 20) fail(doc, {}, "the .glb header is truncated (" + std::to_string(file.size()) + " bytes)", Errc::parse);
  if (u32At(file, 4) != 2) fail(doc, {}, "glb container version " + std::to_string(u32At(file, 4)) + " is not 2", Errc::unsupported);
  const std::uint64_t length = u32At(file, 8);
  if (length > file.size())
    fail(doc, {}, "the .glb length field (" + std::to_string(length) + ") is past the end of the file (" +
                      std::to_string(file.size()) + " bytes)", Errc::parse);
  std::string_view json_text;
  std::size_t at = 12;
  for (int chunk = 0; at + 8 <= length; ++chunk) {
    const std::uint64_t size = u32At(file, at), type = u32At(file, at + 4);
    if (at + 8 + size > length)
      fail(doc, {}, "glb chunk " + std::to_string(chunk) + " (" + std::to_string(size) + " bytes) runs past the end of the file",
           Errc::parse);
    const std::string_view body = file.substr(at + 8, size);
    if (chunk == 0 && type != kChunkJson) fail(doc, {}, "the first glb chunk is not JSON", Errc::parse);
    if (chunk == 0) json_text = body;
    if (chunk == 1 && type == kChunkBin) {
      doc.glb_bin = body;
      doc.has_glb_bin = true;
    }
    at += 8 + ((size + 3) & ~std::uint64_t{3});
  }
  if (json_text.data() == nullptr) fail(doc, {}, "the .glb has no JSON chunk", Errc::parse);
  return json_text;
}

void readJson(Doc& doc, std::string_view text) {
  if (const std::optional<JsonError> e = parseJson(text, doc.tree, kMaxNesting)) {
    Error err = makeError(Errc::parse, "invalid JSON at line " + std::to_string(e->line) + ", column " +
                                           std::to_string(e->column) + ": " + e->message);
    err.file = doc.file.string();
    err.line = e->line;
    throw Fail{std::move(err)};
  }
  doc.root = doc.tree.root();
  if (!doc.root.is_object()) fail(doc, {}, "the document is not a JSON object", Errc::parse);
}

/// The extensions the importer reads (materials.cpp, accessors.cpp): accepted in extensionsRequired.
constexpr std::array<std::string_view, 5> kSupportedRequired = {"KHR_mesh_quantization", "KHR_materials_unlit",
                                                               "KHR_materials_pbrSpecularGlossiness", "KHR_texture_transform",
                                                               "KHR_materials_emissive_strength"};

void checkExtensions(Doc& doc) {
  const json* req = member(doc, doc.root, {}, "extensionsRequired");
  if (req && !req->is_array()) fail(doc, Ptr{} / "extensionsRequired", "is not an array");
  for (std::size_t i = 0; req && i < req->size(); ++i) {
    const json& e = (*req)[i];
    if (!e.is_string()) fail(doc, Ptr{} / "extensionsRequired" / i, "is not a string");
    const std::string name = e.get<std::string>();
    if (std::find(kSupportedRequired.begin(), kSupportedRequired.end(), name) == kSupportedRequired.end())
      fail(doc, Ptr{} / "extensionsRequired" / i, "required extension " + name + " is not supported", Errc::unsupported);
  }
  const json* used = member(doc, doc.root, {}, "extensionsUsed");
  for (std::size_t i = 0; used && used->is_array() && i < used->size(); ++i) {
    if (!(*used)[i].is_string()) continue;
    const std::string name = (*used)[i].get<std::string>();
    if (std::find(kSupportedRequired.begin(), kSupportedRequired.end(), name) != kSupportedRequired.end()) continue;
    if (name.starts_with("KHR_materials_"))
      doc.warn("extension " + name + " is not supported; it is ignored");
  }
}

/// True when a "major.minor" version string is 2.0 or earlier (what this importer reads).
bool atMostTwoZero(const std::string& v) {
  const std::size_t dot = v.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == v.size()) return false;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (i != dot && (v[i] < '0' || v[i] > '9')) return false;
  const std::string major = v.substr(0, dot), minor = v.substr(dot + 1);
  const bool minorZero = minor.find_first_not_of('0') == std::string::npos;
  const std::string m = major.substr(std::min(major.find_first_not_of('0'), major.size()));
  return m.empty() || (m.size() == 1 && (m[0] < '2' || (m[0] == '2' && minorZero)));
}

void checkVersion(Doc& doc) {
  const json* asset = member(doc, doc.root, {}, "asset");
  if (!asset) fail(doc, Ptr{} / "asset", "is missing (not a glTF 2.0 file)");
  const std::string version = stringOf(doc, *asset, Ptr{} / "asset", "version");
  if (version.empty()) fail(doc, Ptr{} / "asset" / "version", "is missing");
  if (!version.starts_with("2."))
    fail(doc, Ptr{} / "asset" / "version", "glTF version " + version + " is not supported (2.x is)", Errc::unsupported);
  const std::string min = stringOf(doc, *asset, Ptr{} / "asset", "minVersion", "2.0");
  if (!atMostTwoZero(min))
    fail(doc, Ptr{} / "asset" / "minVersion",
         "the file needs glTF " + min + " or later (minVersion); this importer reads glTF 2.0", Errc::unsupported);
  doc.asset->up_axis = "Y_UP";
  doc.asset->unit_meter = 1.0f;
}

/// The top-level members' types, and the names of scenes (checked before any file is read).
void checkTopLevel(Doc& doc) {
  for (const char* key : {"accessors", "animations", "buffers", "bufferViews", "images", "materials", "meshes", "nodes",
                          "samplers", "scenes", "skins", "textures", "cameras"})
    topArray(doc, key);
  if (const json* s = member(doc, doc.root, {}, "scene"); s && !s->is_number_unsigned())
    fail(doc, Ptr{} / "scene", "is not the index of a scene");
  const json& scenes = topArray(doc, "scenes");
  for (std::size_t i = 0; i < scenes.size(); ++i) stringOf(doc, scenes[i], Ptr{} / "scenes" / i, "name");
}

}  // namespace

void readDocument(Doc& doc) {
  readFile(doc);
  const std::string_view bytes(doc.file_bytes.get(), doc.file_size);
  std::string_view text = bytes;
  if (bytes.size() >= 4 && u32At(bytes, 0) == kGlbMagic) text = splitGlb(doc, bytes);
  readJson(doc, text);
  checkVersion(doc);
  checkExtensions(doc);
  checkTopLevel(doc);
}

std::vector<std::uint8_t> decodeBase64(const Doc& doc, const Ptr& at, std::string_view text) {
  std::vector<std::uint8_t> out;
  out.reserve(text.size() / 4 * 3);
  std::uint32_t acc = 0;
  int bits = 0;
  for (char c : text) {
    int v;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+' || c == '-') v = 62;
    else if (c == '/' || c == '_') v = 63;
    else if (c == '=') break;
    else fail(doc, at, "the data URI has a character that is not base64", Errc::parse);
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>(acc >> bits));
    }
  }
  return out;
}

bool splitDataUri(std::string_view uri, std::string& mime, std::string_view& payload, bool& base64) {
  if (!uri.starts_with("data:")) return false;
  const std::size_t comma = uri.find(',');
  const std::string_view head = uri.substr(5, comma == std::string_view::npos ? uri.size() - 5 : comma - 5);
  base64 = head.ends_with(";base64");
  mime = std::string(head.substr(0, head.find(';')));
  payload = comma == std::string_view::npos ? std::string_view() : uri.substr(comma + 1);
  return true;
}

ResolvedUri resolveUri(const Doc& doc, const std::string& uri) {
  ResolvedUri r;
  std::string u = percentDecode(uri);
  if (u.starts_with("file://")) u = u.substr(7);
  std::replace(u.begin(), u.end(), '\\', '/');
  const bool scheme = u.find("://") != std::string::npos;
  const bool absolute = scheme || (!u.empty() && u[0] == '/') ||
                        (u.size() >= 2 && std::isalpha(static_cast<unsigned char>(u[0])) && u[1] == ':');
  const fs::path rel = fs::path(u).lexically_normal();
  const bool climbs = !absolute && !rel.empty() && *rel.begin() == "..";
  r.path = absolute ? rel : (doc.dir() / rel).lexically_normal();
  if (doc.options->allow_outside_paths && !scheme) return r;
  if (absolute || climbs) {
    r.refused = true;
    r.why = absolute ? "is absolute" : "leaves the model's folder";
  } else {
    std::error_code ec;
    if (fs::exists(r.path, ec) && !realPathInside(doc.dir(), r.path)) {
      r.refused = true;
      r.why = "leads out of the model's folder through a symbolic link";
    }
  }
  return r;
}

namespace {

/// A buffer's bytes: a decoded data URI or a file read as it is; `size` is set.
std::unique_ptr<std::uint8_t[]> readUriBytes(const Doc& doc, const Ptr& at, const std::string& uri, std::size_t& size) {
  std::string mime;
  std::string_view payload;
  bool base64 = false;
  if (splitDataUri(uri, mime, payload, base64)) {
    if (!base64) fail(doc, at, "a data URI that is not base64 is not supported", Errc::unsupported);
    const std::vector<std::uint8_t> bytes = decodeBase64(doc, at, payload);
    size = bytes.size();
    auto out = std::make_unique_for_overwrite<std::uint8_t[]>(size);
    std::copy(bytes.begin(), bytes.end(), out.get());
    return out;
  }
  const ResolvedUri r = resolveUri(doc, uri);
  if (r.refused) fail(doc, at, "buffer URI '" + uri + "' " + r.why + " (allow_outside_paths is off)", Errc::invalid_data);
  std::error_code ec;
  const std::uintmax_t file_size = fs::file_size(r.path, ec);
  if (ec) fail(doc, at, "cannot read buffer file '" + r.path.string() + "'", Errc::io);
  checkLimit(doc, "buffer file bytes", file_size, "max_file_bytes", doc.options->limits.max_file_bytes);
  std::unique_ptr<std::uint8_t[]> bytes = readWhole<std::uint8_t>(r.path, size);
  if (!bytes) fail(doc, at, "cannot read buffer file '" + r.path.string() + "'", Errc::io);
  return bytes;
}

}  // namespace

void loadBuffers(Doc& doc) {
  const json& buffers = topArray(doc, "buffers");
  for (std::size_t i = 0; i < buffers.size(); ++i) {
    const Ptr at = Ptr{} / "buffers" / i;
    Buffer b;
    b.byte_length = uintOf(doc, buffers[i], at, "byteLength", 0);
    if (!member(doc, buffers[i], at, "byteLength")) fail(doc, at / "byteLength", "is missing");
    const json* uri = member(doc, buffers[i], at, "uri");
    if (uri) {
      if (!uri->is_string()) fail(doc, at / "uri", "is not a string");
      b.storage = readUriBytes(doc, at / "uri", uri->get<std::string>(), b.size);
      b.data = b.storage.get();
    } else if (i == 0 && doc.has_glb_bin) {
      b.data = reinterpret_cast<const std::uint8_t*>(doc.glb_bin.data());
      b.size = doc.glb_bin.size();
    } else {
      fail(doc, at, "has no uri and there is no .glb BIN chunk for it");
    }
    if (b.size < b.byte_length)
      fail(doc, at / "byteLength", "byteLength " + std::to_string(b.byte_length) + " is past the end of the data (" +
                                       std::to_string(b.size) + " bytes)");
    doc.buffers.push_back(std::move(b));
    checkDeadline(doc);
  }
}

}  // namespace ossa::gltf
