// The glTF importer's JSON parser: recursive descent over the text, bounded by
// the nesting limit; containers are built on two scratch stacks and copied into
// the document's blocks when they close, so every array's elements and every
// object's members are contiguous.
#include "json_value.hpp"

#include <algorithm>
#include <charconv>
#include <cstring>
#include <limits>

namespace ossa::gltf {

const JsonValue* JsonValue::find(std::string_view key) const {
  if (kind_ != Kind::object) return nullptr;
  for (std::size_t i = count_; i-- > 0;)
    if (members_[i].key == key) return &members_[i].value;
  return nullptr;
}

double JsonValue::number() const {
  switch (kind_) {
    case Kind::real: return real_;
    case Kind::unsigned_integer: return static_cast<double>(unsigned_);
    case Kind::signed_integer: return static_cast<double>(signed_);
    default: return 0.0;
  }
}

class JsonParser {
 public:
  JsonParser(std::string_view text, JsonDocument& doc, int max_depth)
      : begin_(text.data()), p_(text.data()), end_(text.data() + text.size()), doc_(doc), max_depth_(max_depth),
        block_size_(std::clamp<std::size_t>(text.size() * 2, 4096, std::size_t{4} << 20)) {}

  std::optional<JsonError> run() {
    if (end_ - p_ >= 3 && std::memcmp(p_, "\xEF\xBB\xBF", 3) == 0) p_ += 3;  // a UTF-8 byte order mark is skipped
    skipSpace();
    if (p_ == end_) fail(p_, "there is no JSON value (the text is empty)");
    else if (parseValue(doc_.root_, 0)) {
      skipSpace();
      if (p_ != end_) fail(p_, "unexpected text after the JSON value");
    }
    if (!error_at_) return std::nullopt;
    JsonError e;
    e.byte = static_cast<std::size_t>(error_at_ - begin_);
    e.line = 1 + static_cast<int>(std::count(begin_, error_at_, '\n'));
    const char* line_start = error_at_;
    while (line_start > begin_ && line_start[-1] != '\n') --line_start;
    e.column = 1 + static_cast<int>(error_at_ - line_start);
    e.message = std::move(error_);
    return e;
  }

 private:
  const char* begin_;
  const char* p_;
  const char* end_;
  JsonDocument& doc_;
  int max_depth_;
  std::size_t block_size_;
  std::byte* free_ = nullptr;
  std::size_t free_bytes_ = 0;
  std::vector<JsonValue> items_;     ///< elements of the open arrays
  std::vector<JsonMember> members_;  ///< members of the open objects
  const char* error_at_ = nullptr;
  std::string error_;

  bool fail(const char* at, std::string message) {
    if (!error_at_) {
      error_at_ = at;
      error_ = std::move(message);
    }
    return false;
  }

  /// What is at p_, for a message ("'x'", or "the end of the text").
  std::string found() const {
    if (p_ >= end_) return "the end of the text";
    const unsigned char c = static_cast<unsigned char>(*p_);
    if (c >= 0x20 && c < 0x7F) return std::string("'") + static_cast<char>(c) + "'";
    return "byte " + std::to_string(c);
  }

  template <class T>
  T* allocate(std::size_t n) {
    const std::size_t bytes = (n * sizeof(T) + 15) & ~std::size_t{15};
    if (bytes > free_bytes_) {
      const std::size_t size = std::max(bytes, block_size_);
      doc_.blocks_.push_back(std::make_unique_for_overwrite<std::byte[]>(size));
      free_ = doc_.blocks_.back().get();
      free_bytes_ = size;
    }
    T* out = reinterpret_cast<T*>(free_);
    free_ += bytes;
    free_bytes_ -= bytes;
    return out;
  }

  void skipSpace() {
    while (p_ != end_ && (*p_ == ' ' || *p_ == '\n' || *p_ == '\r' || *p_ == '\t')) ++p_;
  }

  bool parseValue(JsonValue& out, int depth) {
    switch (*p_) {
      case '{': return parseObject(out, depth + 1);
      case '[': return parseArray(out, depth + 1);
      case '"': {
        std::string_view s;
        if (!parseString(s)) return false;
        out.kind_ = JsonValue::Kind::string;
        out.text_ = s.data();
        out.count_ = static_cast<std::uint32_t>(s.size());
        return true;
      }
      case 't': return literal("true", out, JsonValue::Kind::boolean, true);
      case 'f': return literal("false", out, JsonValue::Kind::boolean, false);
      case 'n': return literal("null", out, JsonValue::Kind::null, false);
      default:
        if (*p_ == '-' || (*p_ >= '0' && *p_ <= '9')) return parseNumber(out);
        return fail(p_, "expected a JSON value, found " + found());
    }
  }

  bool literal(std::string_view word, JsonValue& out, JsonValue::Kind kind, bool value) {
    if (static_cast<std::size_t>(end_ - p_) < word.size() || std::memcmp(p_, word.data(), word.size()) != 0)
      return fail(p_, "expected a JSON value, found " + found());
    p_ += word.size();
    out.kind_ = kind;
    out.boolean_ = value;
    return true;
  }

  bool tooDeep() { return fail(p_, "JSON is nested deeper than " + std::to_string(max_depth_) + " levels"); }

  /// After an element: true at ',' (another follows), false at `close` (the
  /// container ends); both are stepped over. Anything else is an error (`bad`).
  bool another(char close, const char* container, bool& bad) {
    skipSpace();
    if (p_ != end_ && (*p_ == ',' || *p_ == close)) return *p_++ == ',';
    bad = !fail(p_, std::string("expected ',' or '") + close + "' in " + container + ", found " + found());
    return false;
  }

  /// Moves the closed container's entries (stack[first..]) into the document's blocks.
  template <class T>
  const T* settle(std::vector<T>& stack, std::size_t first, JsonValue& out, JsonValue::Kind kind) {
    const std::size_t n = stack.size() - first;
    T* entries = allocate<T>(n);
    std::uninitialized_copy(stack.begin() + static_cast<std::ptrdiff_t>(first), stack.end(), entries);
    stack.resize(first);
    out.kind_ = kind;
    out.count_ = static_cast<std::uint32_t>(n);
    return entries;
  }

  bool parseArray(JsonValue& out, int depth) {
    if (depth > max_depth_) return tooDeep();
    ++p_;
    const std::size_t first = items_.size();
    skipSpace();
    bool bad = false;
    if (p_ != end_ && *p_ == ']') ++p_;
    else
      do {
        skipSpace();
        if (p_ == end_) return fail(p_, "an array is not closed");
        JsonValue v;
        if (!parseValue(v, depth)) return false;
        items_.push_back(v);
      } while (another(']', "an array", bad));
    if (bad) return false;
    if (items_.size() - first > std::numeric_limits<std::uint32_t>::max()) return fail(p_, "an array has too many elements");
    out.items_ = settle(items_, first, out, JsonValue::Kind::array);
    return true;
  }

  bool parseObject(JsonValue& out, int depth) {
    if (depth > max_depth_) return tooDeep();
    ++p_;
    const std::size_t first = members_.size();
    skipSpace();
    bool bad = false;
    if (p_ != end_ && *p_ == '}') ++p_;
    else
      do {
        skipSpace();
        if (p_ == end_ || *p_ != '"') return fail(p_, "expected a member name (a string) in an object, found " + found());
        JsonMember m;
        if (!parseString(m.key)) return false;
        skipSpace();
        if (p_ == end_ || *p_ != ':') return fail(p_, "expected ':' after a member name, found " + found());
        ++p_;
        skipSpace();
        if (p_ == end_) return fail(p_, "an object is not closed");
        if (!parseValue(m.value, depth)) return false;
        members_.push_back(m);
      } while (another('}', "an object", bad));
    if (bad) return false;
    if (members_.size() - first > std::numeric_limits<std::uint32_t>::max()) return fail(p_, "an object has too many members");
    out.members_ = settle(members_, first, out, JsonValue::Kind::object);
    return true;
  }

  /// The length of the UTF-8 sequence at p (1-4), or 0 when it is not valid
  /// UTF-8 (overlong forms, surrogates and code points above U+10FFFF included).
  std::size_t utf8Length(const char* p) const {
    const auto at = [&](std::size_t i) { return p + i < end_ ? static_cast<unsigned char>(p[i]) : 0u; };
    const unsigned c = at(0);
    const auto cont = [](unsigned b) { return (b & 0xC0u) == 0x80u; };
    if (c < 0x80) return 1;
    if (c >= 0xC2 && c <= 0xDF) return cont(at(1)) ? 2 : 0;
    if (c >= 0xE0 && c <= 0xEF) {
      const unsigned lo = c == 0xE0 ? 0xA0 : 0x80, hi = c == 0xED ? 0x9F : 0xBF;
      return at(1) >= lo && at(1) <= hi && cont(at(2)) ? 3 : 0;
    }
    if (c >= 0xF0 && c <= 0xF4) {
      const unsigned lo = c == 0xF0 ? 0x90 : 0x80, hi = c == 0xF4 ? 0x8F : 0xBF;
      return at(1) >= lo && at(1) <= hi && cont(at(2)) && cont(at(3)) ? 4 : 0;
    }
    return 0;
  }

  /// Checks the unescaped character at p_ and steps over it.
  bool plainCharacter() {
    const unsigned char c = static_cast<unsigned char>(*p_);
    if (c < 0x20) return fail(p_, "a string holds control character " + std::to_string(c) + " (it must be escaped)");
    const std::size_t n = utf8Length(p_);
    if (n == 0) return fail(p_, "a string is not valid UTF-8");
    p_ += n;
    return true;
  }

  bool parseString(std::string_view& out) {
    const char* open = p_++;
    const char* first = p_;
    while (p_ != end_ && *p_ != '"') {
      if (*p_ == '\\') return parseEscaped(open, first, out);
      if (static_cast<unsigned char>(*p_) >= 0x20 && static_cast<unsigned char>(*p_) < 0x80) ++p_;
      else if (!plainCharacter()) return false;
    }
    if (p_ == end_) return fail(open, "a string is not closed");
    if (static_cast<std::size_t>(p_ - first) > std::numeric_limits<std::uint32_t>::max())
      return fail(open, "a string is longer than 4 GiB");
    out = std::string_view(first, static_cast<std::size_t>(p_ - first));
    ++p_;
    return true;
  }

  /// Four hex digits after "\u" at p_; -1 when they are not.
  long hex4() {
    if (end_ - p_ < 4) return -1;
    long v = 0;
    for (int i = 0; i < 4; ++i) {
      const char c = p_[i];
      const int d = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
      if (d < 0) return -1;
      v = v * 16 + d;
    }
    p_ += 4;
    return v;
  }

  static void appendUtf8(std::string& s, unsigned long cp) {
    if (cp < 0x80) s += static_cast<char>(cp);
    else if (cp < 0x800) {
      s += static_cast<char>(0xC0 | (cp >> 6));
      s += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      s += static_cast<char>(0xE0 | (cp >> 12));
      s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      s += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      s += static_cast<char>(0xF0 | (cp >> 18));
      s += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      s += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  /// "\u" and what follows it (a surrogate pair in two escapes), appended to s.
  bool unicodeEscape(std::string& s) {
    const char* at = p_ - 2;
    long cp = hex4();
    if (cp < 0) return fail(at, "a \\u escape needs four hex digits");
    if (cp >= 0xDC00 && cp <= 0xDFFF) return fail(at, "a \\u escape is a lone low surrogate");
    if (cp >= 0xD800 && cp <= 0xDBFF) {
      if (end_ - p_ < 2 || p_[0] != '\\' || p_[1] != 'u') return fail(at, "a \\u high surrogate is not followed by a low one");
      p_ += 2;
      const long lo = hex4();
      if (lo < 0xDC00 || lo > 0xDFFF) return fail(at, "a \\u high surrogate is not followed by a low one");
      cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
    }
    appendUtf8(s, static_cast<unsigned long>(cp));
    return true;
  }

  /// The rest of a string that has escapes: decoded into the document's storage.
  bool parseEscaped(const char* open, const char* first, std::string_view& out) {
    std::string s(first, p_);
    while (p_ != end_ && *p_ != '"') {
      if (*p_ != '\\') {
        const char* c = p_;
        if (!plainCharacter()) return false;
        s.append(c, p_);
        continue;
      }
      if (end_ - p_ < 2) return fail(open, "a string is not closed");
      const char e = p_[1];
      p_ += 2;
      switch (e) {
        case '"': s += '"'; break;
        case '\\': s += '\\'; break;
        case '/': s += '/'; break;
        case 'b': s += '\b'; break;
        case 'f': s += '\f'; break;
        case 'n': s += '\n'; break;
        case 'r': s += '\r'; break;
        case 't': s += '\t'; break;
        case 'u':
          if (!unicodeEscape(s)) return false;
          break;
        default: return fail(p_ - 2, "unknown escape in a string");
      }
    }
    if (p_ == end_) return fail(open, "a string is not closed");
    if (s.size() > std::numeric_limits<std::uint32_t>::max()) return fail(open, "a string is longer than 4 GiB");
    ++p_;
    doc_.decoded_.push_back(std::move(s));
    out = doc_.decoded_.back();
    return true;
  }

  static bool digit(char c) { return c >= '0' && c <= '9'; }

  bool digits() {
    if (p_ == end_ || !digit(*p_)) return false;
    while (p_ != end_ && digit(*p_)) ++p_;
    return true;
  }

  bool parseNumber(JsonValue& out) {
    const char* start = p_;
    const bool negative = *p_ == '-';
    if (negative) ++p_;
    const char* int_start = p_;
    if (p_ != end_ && *p_ == '0') ++p_;
    else if (!digits()) return fail(start, "a number needs digits after '-'");
    const char* int_end = p_;
    bool integer = true;
    if (p_ != end_ && *p_ == '.') {
      ++p_;
      integer = false;
      if (!digits()) return fail(start, "a number needs digits after '.'");
    }
    if (p_ != end_ && (*p_ == 'e' || *p_ == 'E')) {
      ++p_;
      integer = false;
      if (p_ != end_ && (*p_ == '+' || *p_ == '-')) ++p_;
      if (!digits()) return fail(start, "a number needs digits in its exponent");
    }
    if (integer && integerValue(int_start, int_end, negative, out)) return true;
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(start, p_, v);
    if (ec == std::errc::result_out_of_range) {
      // Too large becomes infinity, too small zero (as strtod gives), and the
      // importer's checks then refuse what must be finite.
      v = outOfRange(start, p_, negative);
    } else if (ec != std::errc() || ptr != p_) {
      return fail(start, "a number cannot be read");
    }
    out.kind_ = JsonValue::Kind::real;
    out.real_ = v;
    return true;
  }

  /// What strtod gives for a number out of double's range: infinity when the
  /// exponent is positive (or absent), zero when it is negative; signed.
  static double outOfRange(const char* start, const char* end, bool negative) {
    const char* e = std::find_if(start, end, [](char c) { return c == 'e' || c == 'E'; });
    const bool small = e != end && e + 1 != end && e[1] == '-';
    const double v = small ? 0.0 : std::numeric_limits<double>::infinity();
    return negative ? -v : v;
  }

  /// An integer literal that fits 64 bits (unsigned when not negative); false
  /// when it does not fit (then it is read as a double, as nlohmann-json does).
  static bool integerValue(const char* first, const char* last, bool negative, JsonValue& out) {
    std::uint64_t v = 0;
    for (const char* c = first; c != last; ++c) {
      const auto d = static_cast<std::uint64_t>(*c - '0');
      if (v > (std::numeric_limits<std::uint64_t>::max() - d) / 10) return false;
      v = v * 10 + d;
    }
    if (!negative) {
      out.kind_ = JsonValue::Kind::unsigned_integer;
      out.unsigned_ = v;
      return true;
    }
    if (v > std::uint64_t{1} << 63) return false;
    out.kind_ = JsonValue::Kind::signed_integer;
    out.signed_ = v == std::uint64_t{1} << 63 ? std::numeric_limits<std::int64_t>::min() : -static_cast<std::int64_t>(v);
    return true;
  }
};

std::optional<JsonError> parseJson(std::string_view text, JsonDocument& out, int max_depth) {
  out = JsonDocument{};
  return JsonParser(text, out, max_depth).run();
}

}  // namespace ossa::gltf
