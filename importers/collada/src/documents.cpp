// External documents: a URL "file.dae#id" names an element of another COLLADA
// document. It resolves relative to the referring document, by the same
// model-folder rule as images (resolveUri); each document is read and parsed
// once per import (DocSet, keyed by canonical path), within a depth and a total
// size budget; a chain that comes back to one of its own documents is a loop.
#include "collada_internal.hpp"

#include <system_error>

namespace ossa::collada {
namespace {

namespace fs = std::filesystem;

/// The canonical form of a path that exists (symbolic links resolved).
std::string canonicalOf(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::canonical(p, ec);
  return (ec ? fs::absolute(p, ec).lexically_normal() : c).string();
}

Error chainError(const Doc& doc, pugi::xml_node where, Errc code, const std::string& what, std::vector<fs::path> chain) {
  return doc.error(where, code, what + ": " + chainText(chain));
}

/// An error when `key` (a canonical path) is one of the documents whose references reached `doc`.
Status checkLoop(const Doc& doc, pugi::xml_node where, const std::string& key) {
  std::vector<fs::path> chain = doc.chain;
  chain.push_back(key);
  for (std::size_t i = 0; i + 1 < doc.chain.size(); ++i)
    if (doc.chain[i].string() == key) return chainError(doc, where, Errc::invalid_data, "external references form a loop", chain);
  return {};
}

/// Checks the budgets for reading `path` (canonical `key`) from `doc`: the depth and the bytes.
Status checkBudget(const Doc& doc, pugi::xml_node where, const fs::path& path, const std::string& key) {
  std::vector<fs::path> chain = doc.chain;
  chain.push_back(key);
  if (chain.size() > DocSet::kMaxDepth)
    return chainError(doc, where, Errc::limit,
                      "external references nest more than " + std::to_string(DocSet::kMaxDepth) + " documents deep", chain);
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  const std::uint64_t limit = doc.options->limits.max_file_bytes;
  if (!ec && doc.set->bytes + size > limit)
    return chainError(doc, where, Errc::limit,
                      "the documents of this model pass " + std::to_string(limit) + " bytes in all (max_file_bytes)", chain);
  return {};
}

/// Reads and parses the external document at `path` (canonical `key`), reached from `doc`.
Result<Doc*> readExternal(Doc& doc, const fs::path& path, const std::string& key) {
  DocSet& set = *doc.set;
  auto ext = std::make_unique<Doc>();
  ext->file = path;
  ext->model = set.model;  // for warnings and the model's folder
  ext->set = &set;
  ext->options = doc.options;
  ext->deadline = doc.deadline;
  ext->chain = doc.chain;
  ext->chain.push_back(key);
  OSSA_TRY(loadDocument(*ext));
  readConversion(*ext);
  set.bytes += ext->buffer.size();
  Doc* d = ext.get();
  set.by_path.emplace(key, d);
  set.by_tree.emplace(d->xml.internal_object(), d);
  set.external.push_back(std::move(ext));
  return static_cast<Doc*>(d);
}

/// The document the file part of a URL names, read on first use.
Result<Doc*> openExternal(Doc& doc, pugi::xml_node where, const std::string& uri) {
  if (!doc.set) return doc.error(where, Errc::unsupported, "reference '" + uri + "' names another document, which is not read here");
  const ResolvedUri r = resolveUri(doc, uri);
  if (r.refused)
    return doc.error(where, Errc::invalid_data,
                     "external document '" + uri + "' " + r.why + " and is refused (pass allow_outside_paths to allow it)");
  std::error_code ec;
  if (r.path.empty() || !fs::is_regular_file(r.path, ec))
    return doc.error(where, Errc::not_found, "external document '" + uri + "' not found");
  const std::string key = canonicalOf(r.path);
  if (key == doc.chain.back().string()) return &doc;  // "self.dae#id"
  OSSA_TRY(checkLoop(doc, where, key));
  if (auto it = doc.set->by_path.find(key); it != doc.set->by_path.end()) return static_cast<Doc*>(it->second);
  OSSA_TRY(checkBudget(doc, where, r.path, key));
  return readExternal(doc, r.path, key);
}

}  // namespace

void DocSet::addModel(Doc& doc) {
  model = &doc;
  doc.set = this;
  doc.chain = {canonicalOf(doc.file)};
  bytes += doc.buffer.size();
  by_path.emplace(doc.chain.back().string(), &doc);
  by_tree.emplace(doc.xml.internal_object(), &doc);
}

Doc& docOf(Doc& doc, pugi::xml_node node) {
  if (!doc.set || !node) return doc;
  auto it = doc.set->by_tree.find(node.root().internal_object());
  return it == doc.set->by_tree.end() ? doc : *it->second;
}

std::string chainText(const std::vector<fs::path>& chain) {
  constexpr std::size_t kShown = 4;  // at each end of a long chain
  std::string s;
  for (std::size_t i = 0; i < chain.size(); ++i) {
    if (chain.size() > 2 * kShown && i == kShown) {
      s += " -> ... (" + std::to_string(chain.size() - 2 * kShown) + " more)";
      i = chain.size() - kShown;
    }
    if (!s.empty()) s += " -> ";
    s += chain[i].filename().string();
  }
  return s;
}

Result<pugi::xml_node> resolveUrl(Doc& doc, pugi::xml_node where, std::string_view url) {
  const std::size_t hash = url.find('#');
  if (hash == std::string_view::npos) {  // "cube": some exporters leave the '#' out
    if (pugi::xml_node bare = doc.byId(url)) {
      doc.warn("reference '" + std::string(url) + "' has no '#'; the element with that id is used");
      return bare;
    }
  }
  if (hash == std::string_view::npos || hash + 1 == url.size())
    return doc.error(where, Errc::invalid_data, "reference '" + std::string(url) + "' has no '#id' fragment");
  Doc* target = &doc;
  if (hash > 0) {
    auto d = openExternal(doc, where, std::string(url.substr(0, hash)));
    if (!d) return d.error();
    target = *d;
  }
  pugi::xml_node n = target->byId(url.substr(hash));
  if (!n)
    return doc.error(where, Errc::not_found,
                     "reference '" + std::string(url) + "' names no element in " +
                         (target == &doc ? std::string("the file") : "'" + target->file.filename().string() + "'"));
  return n;
}

}  // namespace ossa::collada
