#pragma once
// The glTF importer's JSON: a strict RFC 8259 parser into a read-only tree that
// lives in a few large blocks (docs/gltf.md, "Why an own JSON parser").
//
// Strings point into the parsed text (a string with escapes is decoded into the
// document's own storage), so the text must outlive the document. Numbers keep
// nlohmann-json's three kinds: a non-negative integer literal is unsigned, a
// negative one signed, anything with a fraction or an exponent (or an integer
// too large for 64 bits) a double, correctly rounded.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <iterator>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace ossa::gltf {

struct JsonMember;

class JsonValue {
 public:
  enum class Kind : std::uint8_t { null, boolean, signed_integer, unsigned_integer, real, string, array, object };

  /// An array with no elements (what an absent optional array reads as).
  static JsonValue emptyArray() {
    JsonValue v;
    v.kind_ = Kind::array;
    return v;
  }

  Kind kind() const { return kind_; }
  bool is_null() const { return kind_ == Kind::null; }
  bool is_boolean() const { return kind_ == Kind::boolean; }
  bool is_number() const { return kind_ == Kind::signed_integer || kind_ == Kind::unsigned_integer || kind_ == Kind::real; }
  bool is_number_integer() const { return kind_ == Kind::signed_integer || kind_ == Kind::unsigned_integer; }
  bool is_number_unsigned() const { return kind_ == Kind::unsigned_integer; }
  bool is_string() const { return kind_ == Kind::string; }
  bool is_array() const { return kind_ == Kind::array; }
  bool is_object() const { return kind_ == Kind::object; }

  /// Elements of an array, members of an object, 0 for anything else.
  std::size_t size() const { return is_array() || is_object() ? count_ : 0; }
  bool empty() const { return size() == 0; }

  /// Array element i (i < size(); an array only).
  const JsonValue& operator[](std::size_t i) const { return items_[i]; }
  /// The member `key` of an object, nullptr when absent or not an object. A key
  /// given twice: the last one counts, as in nlohmann-json.
  const JsonValue* find(std::string_view key) const;
  bool contains(std::string_view key) const { return find(key) != nullptr; }
  /// The member `key`, which must exist (check with contains() first).
  const JsonValue& operator[](std::string_view key) const { return *find(key); }
  /// An object's members, in file order.
  const JsonMember* members() const { return is_object() ? members_ : nullptr; }

  /// An array's elements (empty range for anything else).
  const JsonValue* begin() const { return is_array() ? items_ : nullptr; }
  const JsonValue* end() const { return is_array() ? items_ + count_ : nullptr; }
  std::reverse_iterator<const JsonValue*> rbegin() const { return std::reverse_iterator<const JsonValue*>(end()); }
  std::reverse_iterator<const JsonValue*> rend() const { return std::reverse_iterator<const JsonValue*>(begin()); }

  /// The text of a string (empty for anything else).
  std::string_view string() const { return is_string() ? std::string_view(text_, count_) : std::string_view(); }
  bool boolean() const { return kind_ == Kind::boolean && boolean_; }
  /// A number as double, or as an integer type (converted as static_cast does;
  /// check the kind first where that matters).
  double number() const;

  template <class T>
  T get() const {
    if constexpr (std::is_same_v<T, std::string>) return std::string(string());
    else if constexpr (std::is_same_v<T, std::string_view>) return string();
    else if constexpr (std::is_same_v<T, bool>) return boolean();
    else if constexpr (std::is_floating_point_v<T>) return static_cast<T>(number());
    else {
      static_assert(std::is_integral_v<T>);
      if (kind_ == Kind::unsigned_integer) return static_cast<T>(unsigned_);
      if (kind_ == Kind::signed_integer) return static_cast<T>(signed_);
      return static_cast<T>(number());
    }
  }

 private:
  friend class JsonParser;
  Kind kind_ = Kind::null;
  std::uint32_t count_ = 0;  ///< elements, members or string bytes
  union {
    bool boolean_;
    std::int64_t signed_;
    std::uint64_t unsigned_;
    double real_;
    const char* text_;
    const JsonValue* items_;
    const JsonMember* members_ = nullptr;
  };
};

struct JsonMember {
  std::string_view key;
  JsonValue value;
};

/// A parsed document: the root value and the blocks that hold the tree.
class JsonDocument {
 public:
  JsonDocument() = default;
  JsonDocument(const JsonDocument&) = delete;
  JsonDocument& operator=(const JsonDocument&) = delete;
  JsonDocument(JsonDocument&&) = default;
  JsonDocument& operator=(JsonDocument&&) = default;

  const JsonValue& root() const { return root_; }

 private:
  friend class JsonParser;
  JsonValue root_;
  std::vector<std::unique_ptr<std::byte[]>> blocks_;
  std::deque<std::string> decoded_;  ///< strings that had escapes
};

/// Why a text is not JSON: the byte where parsing stopped (0-based), its line
/// and column (1-based, column in bytes), and what was wrong there.
struct JsonError {
  std::size_t byte = 0;
  int line = 1, column = 1;
  std::string message;
};

/// Parses `text` (which must outlive `out`). Containers nested deeper than
/// `max_depth` are an error; nothing recurses further than that.
std::optional<JsonError> parseJson(std::string_view text, JsonDocument& out, int max_depth);

}  // namespace ossa::gltf
