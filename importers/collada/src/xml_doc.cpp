// The document: reading the file into an owned buffer, pugixml in place, line
// numbers from offsets, element paths, errors and warnings. The id index is in
// id_index.cpp, number parsing from element text in number_text.cpp, <source>
// reading in source.cpp.
#include "collada_internal.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <thread>

namespace ossa::collada {
namespace {

/// Rejects DOCTYPE declarations that declare entities: pugixml never expands
/// them, so a document relying on them would silently read wrong text.
const char* findEntityDecl(const FileBuffer& buf) {
  // A DOCTYPE belongs to the prolog, before the root element (near the start
  // of the file): only that part is searched.
  std::string_view s(buf.data(), buf.size());
  const std::size_t root = s.find("<COLLADA");
  std::string_view prolog = s.substr(0, root);
  std::size_t doctype = prolog.find("<!DOCTYPE");
  if (doctype == std::string_view::npos) return nullptr;
  std::size_t ent = prolog.find("<!ENTITY", doctype);
  if (ent != std::string_view::npos) return buf.data() + ent;
  return nullptr;
}

}  // namespace

void Doc::indexNewlines() const {
  if (newlines_indexed) return;
  newlines_indexed = true;
  std::ifstream in(file, std::ios::binary);
  std::vector<char> chunk(std::size_t(1) << 16);
  std::size_t base = 0;
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const auto n = static_cast<std::size_t>(in.gcount());
    if (n == 0) break;
    const char* const begin = chunk.data();
    for (const char* q = begin; (q = static_cast<const char*>(std::memchr(q, '\n', n - static_cast<std::size_t>(q - begin)))); ++q)
      newlines.push_back(base + static_cast<std::size_t>(q - begin));
    base += n;
  }
}

int Doc::lineOfOffset(std::ptrdiff_t offset) const {
  if (offset < 0 || converted) return 0;  // a converted document's offsets are not the file's
  indexNewlines();
  auto it = std::lower_bound(newlines.begin(), newlines.end(), static_cast<std::size_t>(offset));
  return static_cast<int>(it - newlines.begin()) + 1;
}

int Doc::line(pugi::xml_node node) const {
  if (!node) return 0;
  return lineOfOffset(node.offset_debug());
}

int Doc::lineOfPointer(const char* p) const {
  if (buffer.empty() || p < buffer.data() || p >= buffer.data() + buffer.size()) return 0;
  return lineOfOffset(p - buffer.data());
}

std::string elementPath(pugi::xml_node node) {
  std::vector<std::string> parts;
  for (pugi::xml_node n = node; n && n.type() == pugi::node_element; n = n.parent()) {
    if (std::strcmp(n.name(), "COLLADA") == 0 && n.parent().type() == pugi::node_document) break;
    std::string part = n.name();
    if (const char* id = attr(n, "id").value(); *id) {
      part += "[@id='";
      part += id;
      part += "']";
    } else if (const char* sid = attr(n, "sid").value(); *sid) {
      part += "[@sid='";
      part += sid;
      part += "']";
    }
    parts.push_back(std::move(part));
  }
  std::string path;
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
    if (!path.empty()) path += '/';
    path += *it;
  }
  return path;
}

Error Doc::error(pugi::xml_node node, Errc code, std::string message) const {
  Error e = makeError(code, std::move(message));
  e.file = file.string();
  e.line = line(node);
  e.element = elementPath(node);
  return e;
}

Error Doc::errorAt(pugi::xml_node node, const char* p, Errc code, std::string message) const {
  Error e = error(node, code, std::move(message));
  if (int l = lineOfPointer(p); l > 0) e.line = l;
  return e;
}

void Doc::warn(std::string message) {
  if (model) return model->warn(file.filename().string() + ": " + message);
  if (std::find(warnings.begin(), warnings.end(), message) == warnings.end()) warnings.push_back(std::move(message));
}


Result<pugi::xml_node> requireChild(const Doc& doc, pugi::xml_node node, const char* name) {
  pugi::xml_node c = node.child(name);
  if (!c) return doc.error(node, Errc::invalid_data, std::string("missing <") + name + "> element");
  return c;
}

namespace {
// ASan builds default to one parse thread: LeakSanitizer's exit-time tracer
// crashed after imports that used two (docs/reliability.md section 8). An
// explicit ImportOptions::parse_threads still gets its threads, so the
// two-thread tests run under ASan too.
#if defined(__SANITIZE_ADDRESS__)
const unsigned kDefaultParseThreads = 1;
#else
const unsigned kDefaultParseThreads = std::clamp(std::thread::hardware_concurrency(), 1u, 2u);
#endif
}  // namespace

Status loadDocument(Doc& doc) {
  const int threads = doc.options ? doc.options->parse_threads : 0;
  doc.threads = threads > 0 ? static_cast<unsigned>(std::min(threads, 8)) : kDefaultParseThreads;
  std::error_code ec;
  auto status = std::filesystem::status(doc.file, ec);
  auto ioError = [&](std::string msg) {
    Error e = makeError(Errc::io, std::move(msg));
    e.file = doc.file.string();
    return e;
  };
  if (ec || !std::filesystem::exists(status)) return ioError("file does not exist");
  if (std::filesystem::is_directory(status)) return ioError("is a directory, not a COLLADA file");
  if (!std::filesystem::is_regular_file(status)) return ioError("is not a regular file");
  std::ifstream in(doc.file, std::ios::binary);
  if (!in) return ioError(std::string("cannot be opened for reading: ") + std::strerror(errno));
  in.seekg(0, std::ios::end);
  std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size < 0) return ioError("cannot be read");
  if (size == 0) return ioError("is empty");
  doc.buffer.allocate(static_cast<std::size_t>(size));
  if (!in.read(doc.buffer.data(), size)) return ioError("cannot be read");

  if (const char* ent = findEntityDecl(doc.buffer)) {
    Error e = makeError(Errc::unsupported, "DOCTYPE with ENTITY declarations is not supported (entities are never expanded)");
    e.file = doc.file.string();
    e.line = doc.lineOfPointer(ent);
    return e;
  }

  // parse_default without parse_eol would keep \r; we keep eol normalisation
  // (it only moves characters inside a text, so offsets of elements stay valid).
  // parse_embed_pcdata stores an element's leading text in the element itself
  // (one node fewer per array); text is read with child_value().
  const unsigned flags = (pugi::parse_default & ~pugi::parse_doctype) | pugi::parse_embed_pcdata;
  // A UTF-16 document (its byte order mark says so) is converted by pugixml into a
  // buffer of its own; everything else is read as UTF-8, in place.
  const auto* b = reinterpret_cast<const unsigned char*>(doc.buffer.data());
  const bool utf16 = doc.buffer.size() >= 2 && ((b[0] == 0xFF && b[1] == 0xFE) || (b[0] == 0xFE && b[1] == 0xFF));
  doc.converted = utf16;
  pugi::xml_parse_result r = doc.xml.load_buffer_inplace(doc.buffer.data(), doc.buffer.size(), flags,
                                                         utf16 ? pugi::encoding_auto : pugi::encoding_utf8);
  if (!r) {
    Error e = makeError(Errc::parse, std::string("malformed XML: ") + r.description());
    e.file = doc.file.string();
    e.line = doc.lineOfOffset(r.offset);
    return e;
  }
  doc.root = doc.xml.child("COLLADA");
  if (!doc.root) {
    Error e = makeError(Errc::parse, "not a COLLADA document: the root element is not <COLLADA>");
    e.file = doc.file.string();
    e.line = doc.line(doc.xml.document_element());
    return e;
  }

  indexDocumentIds(doc);
  return {};
}

}  // namespace ossa::collada
