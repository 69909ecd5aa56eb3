// The document: reading the file into an owned buffer, pugixml in place, line
// numbers from offsets, element paths, id index, and number parsing with
// std::from_chars straight from the buffer (no allocation per number).
#include "collada_internal.hpp"
#include "parse_numbers.hpp"

#include <algorithm>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <system_error>
#include <thread>

namespace ossa::collada {
namespace {

using numbers::isSpace;

/// An element's text: its first PCDATA/CDATA (embedded in the element by parse_embed_pcdata).
const char* textOf(pugi::xml_node node) { return node.child_value(); }

std::string quoted(const char* p, const char* end) {
  const char* q = p;
  while (q < end && !isSpace(*q) && q - p < 24) ++q;
  std::string r(1, '\'');  // built by appending: GCC 12's -Wrestrict misfires on "'" + std::string + "'"
  r.append(p, static_cast<std::size_t>(q - p));
  r += '\'';
  return r;
}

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

/// "float_array", "Name_array", ...: an element name ending in "_array".
bool isArrayName(const char* name) {
  const std::size_t n = std::strlen(name);
  return n > 6 && std::memcmp(name + n - 6, "_array", 6) == 0;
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
  if (offset < 0) return 0;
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
  if (std::find(warnings.begin(), warnings.end(), message) == warnings.end()) warnings.push_back(std::move(message));
}

namespace {
/// A fast hash of an id (8 bytes at a time, inline): ids are long ("#boyShape-skin-map-channel1").
inline std::uint64_t hashId(std::string_view s) {
  constexpr std::uint64_t kMul = 0x9E3779B97F4A7C15ull;
  std::uint64_t h = s.size() * kMul;
  const char* p = s.data();
  std::size_t n = s.size();
  for (; n >= 8; n -= 8, p += 8) {
    std::uint64_t w;
    std::memcpy(&w, p, sizeof w);
    h = (h ^ w) * kMul;
    h ^= h >> 29;
  }
  std::uint64_t w = 0;
  for (std::size_t i = 0; i < n; ++i) w |= static_cast<std::uint64_t>(static_cast<unsigned char>(p[i])) << (8 * i);
  h = (h ^ w) * kMul;
  return h ^ (h >> 32);
}
}  // namespace

const Doc::ParsedArray* Doc::findArray(std::string_view text, bool is_names, std::int64_t count) const {
  if (text.size() > kArrayCacheBytes) return nullptr;
  for (const ParsedArray& c : array_cache)
    if (c.is_names == is_names && c.text.size() == text.size() && (count < 0 || c.size() == static_cast<std::size_t>(count)) &&
        std::memcmp(c.text.data(), text.data(), text.size()) == 0)
      return &c;
  return nullptr;
}

void Doc::rememberArray(const ParsedArray& array) {
  if (array.text.size() > kArrayCacheBytes || array.size() == 0) return;
  if (array_cache.size() < kArrayCacheEntries) array_cache.push_back(array);
  else array_cache[array_cache_next] = array;
  array_cache_next = (array_cache_next + 1) % kArrayCacheEntries;
}

void Doc::indexIds() {
  std::size_t size = 16;
  while (size < 2 * ids.size()) size *= 2;
  id_slots.assign(size, kNoId);
  const std::size_t mask = size - 1;
  for (std::size_t e = 0; e < ids.size(); ++e) {
    for (std::size_t i = hashId(ids[e].first) & mask;; i = (i + 1) & mask) {
      if (id_slots[i] == kNoId) {
        id_slots[i] = static_cast<std::uint32_t>(e);
        break;
      }
      if (ids[id_slots[i]].first == ids[e].first) break;  // a duplicate id: the first one stays
    }
  }
}

std::uint32_t Doc::idIndex(std::string_view ref) const {
  if (!ref.empty() && ref.front() == '#') ref.remove_prefix(1);
  if (id_slots.empty()) return kNoId;
  const std::size_t mask = id_slots.size() - 1;
  for (std::size_t i = hashId(ref) & mask;; i = (i + 1) & mask) {
    const std::uint32_t e = id_slots[i];
    if (e == kNoId || ids[e].first == ref) return e;
  }
}

pugi::xml_node Doc::byId(std::string_view ref) const {
  const std::uint32_t e = idIndex(ref);
  return e == kNoId ? pugi::xml_node() : ids[e].second;
}

Result<pugi::xml_node> Doc::ref(pugi::xml_node node, const char* attr) const {
  pugi::xml_attribute a = collada::attr(node, attr);
  if (!a || !*a.value()) return error(node, Errc::invalid_data, std::string("missing attribute '") + attr + "'");
  std::string_view v = a.value();
  if (v.front() != '#')
    return error(node, Errc::unsupported,
                 std::string("reference '") + a.value() + "' is not a local '#id' reference (external documents are not supported)");
  pugi::xml_node target = byId(v);
  if (!target) return error(node, Errc::not_found, std::string("reference '") + a.value() + "' names no element in the file");
  return target;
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
  pugi::xml_parse_result r = doc.xml.load_buffer_inplace(doc.buffer.data(), doc.buffer.size(), flags, pugi::encoding_utf8);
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

  // Index every id (iterative walk: deep documents must not overflow the stack;
  // every pugixml accessor is a call, so each node costs as few as possible).
  pugi::xml_node n = doc.root;
  while (true) {
    if (n.type() == pugi::node_element) {
      // Data arrays (float_array, Name_array, ...) are never looked up by id
      // (a <source> reads its own array): they stay out of the index.
      if (const char* id = attr(n, "id").value(); *id && !isArrayName(n.name())) doc.ids.emplace_back(std::string_view(id), n);
      if (pugi::xml_node c = n.first_child()) {
        n = c;
        continue;
      }
    }
    // Up to the nearest ancestor with a next sibling, never past the root.
    pugi::xml_node next;
    while (n != doc.root && !(next = n.next_sibling())) n = n.parent();
    if (!next) break;
    n = next;
  }
  doc.indexIds();
  return {};
}

// ---- numbers -------------------------------------------------------------

const char* Doc::readableEnd(const char* p, const char* end) const {
  const char* data = buffer.data();
  if (data && p >= data && p <= data + buffer.size()) return data + buffer.size() + FileBuffer::kPadding;
  return end;
}

IntReader::IntReader(const Doc& doc, pugi::xml_node node) : doc_(&doc), node_(node), p_(textOf(node)) {
  end_ = p_ + std::strlen(p_);
  limit_ = doc.readableEnd(p_, end_);
  if (doc.threads > 1 && static_cast<std::size_t>(end_ - p_) >= numbers::kParallelBytes) startAhead();
}

IntReader::~IntReader() {
  if (ahead_thread_.joinable()) ahead_thread_.join();
}

void IntReader::startAhead() {
  // The second half of the text is parsed on a helper thread while read()
  // streams the first; read() serves it from `ahead_` once it gets there.
  const char* bounds[3];
  numbers::splitAtSpaces(p_, end_, 2, bounds);
  mid_ = bounds[1];
  ahead_.allocate(numbers::maxValues(mid_, end_) * sizeof(std::int64_t));
  try {
    ahead_thread_ = std::thread([this] {
      ahead_scan_ = numbers::scanInts(mid_, end_, limit_, reinterpret_cast<std::int64_t*>(ahead_.data()), numbers::maxValues(mid_, end_));
    });
  } catch (const std::system_error&) {  // no thread to be had: the whole text streams here
    mid_ = nullptr;
  }
}

Status IntReader::readAhead(std::int64_t* out, std::size_t n, std::size_t& got) {
  if (ahead_thread_.joinable()) ahead_thread_.join();
  const std::size_t left = ahead_scan_.count - ahead_used_;
  const std::size_t take = std::min(n - got, left);
  std::memcpy(out + got, reinterpret_cast<const std::int64_t*>(ahead_.data()) + ahead_used_, take * sizeof(std::int64_t));
  ahead_used_ += take;
  got += take;
  if (got < n && ahead_scan_.bad) {
    p_ = ahead_scan_.bad;
    return doc_->errorAt(node_, p_, Errc::parse, "not a valid integer number: " + quoted(p_, end_));
  }
  if (ahead_used_ == ahead_scan_.count) p_ = ahead_scan_.bad ? ahead_scan_.bad : end_;
  return {};
}

Status IntReader::read(std::int64_t* out, std::size_t n, std::size_t& got) {
  got = 0;
  if (mid_ && p_ >= mid_) {
    OSSA_TRY(readAhead(out, n, got));
    consumed_ += got;
    return {};
  }
  const numbers::Scan s = numbers::scanInts(p_, mid_ ? mid_ : end_, limit_, out, n);
  got = s.count;
  p_ = s.stop;
  if (s.bad) return doc_->errorAt(node_, p_, Errc::parse, "not a valid integer number: " + quoted(p_, end_));
  if (mid_ && got < n && p_ >= mid_) {
    p_ = mid_;
    OSSA_TRY(readAhead(out, n, got));
  }
  consumed_ += got;
  return {};
}

Result<std::size_t> IntReader::total() {
  std::int64_t chunk[256];
  for (std::size_t got = 1; got > 0;) OSSA_TRY(read(chunk, 256, got));
  return consumed_;
}

namespace {
/// "count=N but the element holds M values".
Error countMismatch(const Doc& doc, pugi::xml_node node, std::int64_t expected, std::size_t n) {
  return doc.error(node, Errc::invalid_data, "count=" + std::to_string(expected) + " but the element holds " + std::to_string(n) + " values");
}
}  // namespace

Status parseFloats(Doc& doc, pugi::xml_node node, std::int64_t expected, FloatArray& out) {
  const char* p = textOf(node);
  const char* const end = p + std::strlen(p);
  // Room for as many values as the text can describe (a character and a
  // separator each): reserved, never zero-filled; untouched pages cost nothing.
  out.allocate(numbers::maxValues(p, end));
  const numbers::Scan s = numbers::parseFloatsParallel(p, end, doc.readableEnd(p, end), out.data(), doc.threads);
  out.resize(s.count);
  if (s.bad && s.nonfinite) return doc.errorAt(node, s.bad, Errc::invalid_data, "NaN or infinite number " + quoted(s.bad, end));
  if (s.bad) return doc.errorAt(node, s.bad, Errc::parse, "not a valid floating-point number: " + quoted(s.bad, end));
  if (s.comma) doc.warn("numbers written with a decimal comma (e.g. '1,5') are read as decimal numbers");
  if (expected >= 0 && static_cast<std::int64_t>(s.count) != expected) return countMismatch(doc, node, expected, s.count);
  return {};
}

Status parseFloats(Doc& doc, pugi::xml_node node, std::int64_t expected, std::vector<float>& out) {
  FloatArray values;
  OSSA_TRY(parseFloats(doc, node, expected, values));
  out.assign(values.data(), values.data() + values.size());
  return {};
}

Status parseInts(Doc& doc, pugi::xml_node node, std::int64_t expected, std::vector<std::int64_t>& out) {
  const char* p = textOf(node);
  const char* const end = p + std::strlen(p);
  out.clear();
  std::size_t n = 0;
  numbers::Scan s;
  if (doc.threads > 1 && static_cast<std::size_t>(end - p) >= numbers::kParallelBytes) {
    FileBuffer scratch;  // parsed into unfilled room, then copied once
    scratch.allocate(numbers::maxValues(p, end) * sizeof(std::int64_t));
    auto* values = reinterpret_cast<std::int64_t*>(scratch.data());
    s = numbers::parseIntsParallel(p, end, doc.readableEnd(p, end), values, doc.threads);
    n = s.count;
    out.assign(values, values + n);
  } else {
    // Reserved to the most the text can hold (untouched capacity costs no
    // memory), so the vector never grows by copying; chunks keep the
    // zero-filling of resize() to what is written.
    out.reserve(numbers::maxValues(p, end));
    constexpr std::size_t kChunk = 4096;
    do {
      out.resize(n + kChunk);
      s = numbers::scanInts(p, end, doc.readableEnd(p, end), out.data() + n, kChunk);
      n += s.count;
      p = s.stop;
    } while (!s.bad && s.count == kChunk);
  }
  out.resize(n);
  if (s.bad) return doc.errorAt(node, s.bad, Errc::parse, "not a valid integer number: " + quoted(s.bad, end));
  if (expected >= 0 && static_cast<std::int64_t>(n) != expected) return countMismatch(doc, node, expected, n);
  return {};
}

Status parseNames(Doc& doc, pugi::xml_node node, std::int64_t expected, std::vector<std::string_view>& out) {
  out.clear();
  const char* p = textOf(node);
  const char* end = p + std::strlen(p);
  std::size_t capacity = static_cast<std::size_t>(end - p) / 2 + 1;
  if (expected >= 0 && static_cast<std::uint64_t>(expected) > capacity)
    return doc.error(node, Errc::invalid_data,
                     "count=" + std::to_string(expected) + " but the element's text holds at most " + std::to_string(capacity) + " names");
  if (expected >= 0) out.reserve(static_cast<std::size_t>(expected));
  while (true) {
    while (p < end && isSpace(*p)) ++p;
    if (p >= end) break;
    const char* q = p;
    while (q < end && !isSpace(*q)) ++q;
    out.emplace_back(p, static_cast<std::size_t>(q - p));
    p = q;
  }
  if (expected >= 0 && static_cast<std::int64_t>(out.size()) != expected)
    return doc.error(node, Errc::invalid_data,
                     "count=" + std::to_string(expected) + " but the element holds " + std::to_string(out.size()) + " names");
  return {};
}

Result<std::int64_t> countAttr(Doc& doc, pugi::xml_node node, std::string_view attr, std::int64_t fallback, std::int64_t max) {
  return countValue(doc, node, collada::attr(node, attr), attr, fallback, max);
}

Result<std::int64_t> countValue(Doc& doc, pugi::xml_node node, pugi::xml_attribute a, std::string_view name, std::int64_t fallback,
                                std::int64_t max) {
  if (!a) return fallback;
  const char* s = a.value();
  // The usual count: up to 18 digits and the end of the value.
  std::int64_t v = 0;
  const char* q = s;
  while (static_cast<unsigned>(*q - '0') < 10u && q - s < 18) v = v * 10 + (*q++ - '0');
  if (q == s || *q != '\0') {
    const char* end = s + std::strlen(s);
    auto [ptr, ec] = std::from_chars(s, end, v);
    if (ec != std::errc() || ptr != end)
      return doc.error(node, Errc::parse, "attribute " + std::string(name) + "='" + a.value() + "' is not an integer");
  }
  if (v < 0) return doc.error(node, Errc::invalid_data, "attribute " + std::string(name) + "=" + a.value() + " is negative");
  if (v > max)
    return doc.error(node, Errc::invalid_data,
                     "attribute " + std::string(name) + "=" + a.value() + " is larger than the file can describe");
  return v;
}

mat4 rowMajor(const float* v) {
  mat4 m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[c][r] = v[r * 4 + c];
  return m;
}

bool parseLooseFloat(std::string_view s, float& out) {
  std::string t(s);
  std::replace(t.begin(), t.end(), ',', '.');
  std::size_t b = t.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return false;
  std::size_t e = t.find_last_not_of(" \t\r\n");
  t = t.substr(b, e - b + 1);
  const char* p = t.c_str();
  if (*p == '+') ++p;
  auto [ptr, ec] = std::from_chars(p, t.c_str() + t.size(), out);
  return ec == std::errc() && ptr == t.c_str() + t.size() && std::isfinite(out);
}

namespace {
/// Reads a <source> element: its data array and accessor.
Status readSource(Doc& doc, pugi::xml_node node, Source& src) {
  src.node = node;
  const std::int64_t maxCount = static_cast<std::int64_t>(doc.buffer.size());
  pugi::xml_node array;
  for (pugi::xml_node c = node.first_child(); c; c = c.next_sibling()) {
    const char* n = c.name();
    if (nameIs(n, "float_array") || nameIs(n, "Name_array") || nameIs(n, "IDREF_array") || nameIs(n, "int_array") ||
        nameIs(n, "bool_array") || nameIs(n, "SIDREF_array") || nameIs(n, "token_array")) {
      array = c;
      break;
    }
  }
  if (!array) return doc.error(node, Errc::invalid_data, "the <source> has no data array");
  auto cnt = countAttr(doc, array, "count", -1, maxCount);
  if (!cnt) return cnt.error();
  const char* an = array.name();
  const bool names = !(nameIs(an, "float_array") || nameIs(an, "int_array"));
  if (nameIs(an, "bool_array")) return doc.error(array, Errc::unsupported, "bool_array sources are not supported here");
  src.is_names = names;
  // A repeat of a recent short array views its values (its own count is still checked).
  const char* t = textOf(array);
  const std::string_view text(t, std::strlen(t));
  if (const Doc::ParsedArray* c = doc.findArray(text, names, *cnt)) {
    src.floats = c->floats;
    src.names = c->names;
  } else if (names) {
    std::vector<std::string_view>& v = doc.name_store.emplace_back();
    OSSA_TRY(parseNames(doc, array, *cnt, v));
    src.names = v;
    doc.rememberArray({text, true, {}, src.names});
  } else {
    FloatArray& v = doc.float_store.emplace_back();
    OSSA_TRY(parseFloats(doc, array, *cnt, v));
    src.floats = v;
    doc.rememberArray({text, false, src.floats, {}});
  }
  const std::size_t length = names ? src.names.size() : src.floats.size();
  src.length = length;
  pugi::xml_node accessor = childNamed(childNamed(node, "technique_common"), "accessor");
  if (!accessor) {
    src.count = length;
    src.stride = 1;
    return {};
  }
  pugi::xml_attribute count_a, stride_a, offset_a;
  for (pugi::xml_attribute a = accessor.first_attribute(); a; a = a.next_attribute()) {
    const char* n = a.name();
    if (nameIs(n, "count")) count_a = a;
    else if (nameIs(n, "stride")) stride_a = a;
    else if (nameIs(n, "offset")) offset_a = a;
  }
  auto count = countValue(doc, accessor, count_a, "count", -1, maxCount);
  if (!count) return count.error();
  if (*count < 0) return doc.error(accessor, Errc::invalid_data, "the <accessor> has no count");
  auto stride = countValue(doc, accessor, stride_a, "stride", 1, maxCount);
  if (!stride) return stride.error();
  auto offset = countValue(doc, accessor, offset_a, "offset", 0, maxCount);
  if (!offset) return offset.error();
  if (*stride == 0) return doc.error(accessor, Errc::invalid_data, "accessor stride=0");
  std::size_t params = 0;
  for (pugi::xml_node p : childrenNamed(accessor, "param")) {
    (void)p;
    ++params;
  }
  if (params > static_cast<std::size_t>(*stride))
    return doc.error(accessor, Errc::invalid_data,
                     "accessor has " + std::to_string(params) + " params but stride=" + std::to_string(*stride));
  src.count = static_cast<std::size_t>(*count);
  src.stride = static_cast<std::size_t>(*stride);
  src.offset = static_cast<std::size_t>(*offset);
  src.params = params;
  std::uint64_t need = src.count == 0 ? 0 : src.offset + (src.count - 1) * src.stride + std::max<std::size_t>(params, 1);
  if (need > length)
    return doc.error(accessor, Errc::invalid_data,
                     "accessor (count=" + std::to_string(src.count) + ", stride=" + std::to_string(src.stride) +
                         ", offset=" + std::to_string(src.offset) + ") reads past the end of its array of " +
                         std::to_string(length) + " values");
  return {};
}
}  // namespace

Result<const Source*> getSource(Doc& doc, pugi::xml_node referrer, std::string_view url, std::size_t min_stride) {
  if (url.empty() || url.front() != '#')
    return doc.error(referrer, Errc::invalid_data, "source reference '" + std::string(url) + "' is not a '#id' reference");
  const std::uint32_t e = doc.idIndex(url);
  if (e == Doc::kNoId) return doc.error(referrer, Errc::not_found, "source '" + std::string(url) + "' names no element in the file");
  pugi::xml_node node = doc.ids[e].second;
  if (!nameIs(node.name(), "source"))
    return doc.error(referrer, Errc::invalid_data, "'" + std::string(url) + "' is a <" + node.name() + ">, not a <source>");
  if (doc.source_of_id.empty()) doc.source_of_id.assign(doc.ids.size(), nullptr);
  const Source*& slot = doc.source_of_id[e];
  if (!slot) {
    Source& src = doc.source_store.emplace_back();
    OSSA_TRY(readSource(doc, node, src));
    slot = &src;
  }
  const Source* s = slot;
  OSSA_TRY(requireWidth(doc, s, min_stride));
  return s;
}

Status requireWidth(const Doc& doc, const Source* s, std::size_t width) {
  if (s->stride < width)
    return doc.error(s->node, Errc::invalid_data,
                     "source stride " + std::to_string(s->stride) + " is too small: " + std::to_string(width) + " values per element are needed");
  if (!s->fits(width))
    return doc.error(s->node, Errc::invalid_data,
                     "accessor (count=" + std::to_string(s->count) + ", stride=" + std::to_string(s->stride) + ", offset=" +
                         std::to_string(s->offset) + ") reads past the end of its array of " + std::to_string(s->length) + " values");
  return {};
}

}  // namespace ossa::collada
