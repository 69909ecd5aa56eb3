// Numbers from element text: whitespace-separated floats, integers and names
// parsed with the primitives of parse_numbers.hpp straight from the buffer (no
// allocation per number), the streaming IntReader, count attributes. Errors
// carry the line of the offending number.
#include "collada_internal.hpp"
#include "parse_numbers.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string>
#include <system_error>
#include <thread>

namespace ossa::collada {
namespace {

using numbers::isSpace;

/// The first few characters of a bad number, quoted, for messages.
std::string quoted(const char* p, const char* end) {
  const char* q = p;
  while (q < end && !isSpace(*q) && q - p < 24) ++q;
  std::string r(1, '\'');  // built by appending: GCC 12's -Wrestrict misfires on "'" + std::string + "'"
  r.append(p, static_cast<std::size_t>(q - p));
  r += '\'';
  return r;
}

}  // namespace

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

namespace {
/// "<float_array id='x'> holds N values but count=M; the first M are read".
void warnExtraValues(Doc& doc, pugi::xml_node node, std::size_t n, std::int64_t count) {
  doc.warn("<" + std::string(node.name()) + " id='" + attrValue(node, "id") + "'> holds " + std::to_string(n) + " values but count=" +
           std::to_string(count) + "; the first " + std::to_string(count) + " are read");
}
}  // namespace

Error nonfiniteError(const Doc& doc, pugi::xml_node node, const NonFinite& nf) {
  return doc.errorAt(node, nf.at, Errc::invalid_data, "NaN or infinite number " + nf.text);
}

Status parseArrayFloats(Doc& doc, pugi::xml_node node, std::int64_t count, FloatArray& out, NonFinite& nonfinite) {
  const char* p = textOf(node);
  const char* const end = p + std::strlen(p);
  const char* const limit = doc.readableEnd(p, end);
  const std::size_t cap = numbers::maxValues(p, end);
  out.allocate(cap);
  numbers::Scan s = numbers::parseFloatsParallel(p, end, limit, out.data(), doc.threads);
  std::size_t n = s.count;
  bool comma = s.comma;
  // NaN and infinities are valid xs:float forms: kept, the rest read on this thread.
  while (s.bad && s.nonfinite) {
    if (!nonfinite.at) nonfinite = {s.bad, quoted(s.bad, end)};
    const char* next = numbers::parseFloat(s.bad, end, limit, out.data()[n], comma);
    ++n;
    s = numbers::scanFloats(next, end, limit, out.data() + n, cap - n);
    n += s.count;
    comma = comma || s.comma;
  }
  out.resize(n);
  if (s.bad) return doc.errorAt(node, s.bad, Errc::parse, "not a valid floating-point number: " + quoted(s.bad, end));
  if (comma) doc.warn("numbers written with a decimal comma (e.g. '1,5') are read as decimal numbers");
  if (count >= 0 && n < static_cast<std::size_t>(count)) return countMismatch(doc, node, count, n);
  if (count >= 0 && n > static_cast<std::size_t>(count)) {
    warnExtraValues(doc, node, n, count);
    out.resize(static_cast<std::size_t>(count));
  }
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
  if (expected >= 0 && static_cast<std::int64_t>(out.size()) < expected)
    return doc.error(node, Errc::invalid_data,
                     "count=" + std::to_string(expected) + " but the element holds " + std::to_string(out.size()) + " names");
  if (expected >= 0 && static_cast<std::int64_t>(out.size()) > expected) {
    warnExtraValues(doc, node, out.size(), expected);
    out.resize(static_cast<std::size_t>(expected));
  }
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

}  // namespace ossa::collada
