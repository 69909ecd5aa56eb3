// The glTF importer's own JSON parser (importers/gltf/src/json_value.hpp),
// checked against nlohmann-json, a strict RFC 8259 parser: both must accept
// the same texts and give the same values, on hand-written cases, on random
// documents and on random mutations of them.
#include "json_value.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <bit>
#include <cmath>
#include <random>
#include <string>

namespace ossa::gltf {
namespace {

using nlohmann::json;

/// What nlohmann-json makes of a text: the value, or why it refused it.
struct Reference {
  bool ok = false;
  bool out_of_range = false;  ///< a number beyond double's range: nlohmann refuses it, Ossa reads +-inf or 0
  json value;
};

Reference reference(const std::string& text) {
  Reference r;
  try {
    r.value = json::parse(text);
    r.ok = true;
  } catch (const json::parse_error&) {
  } catch (const json::out_of_range&) {
    r.out_of_range = true;
  }
  return r;
}

/// Empty when `got` equals `want`, else where they differ.
std::string compare(const JsonValue& got, const json& want, const std::string& at = "") {
  switch (want.type()) {
    case json::value_t::null: return got.is_null() ? "" : at + ": not null";
    case json::value_t::boolean:
      return got.is_boolean() && got.boolean() == want.get<bool>() ? "" : at + ": boolean differs";
    case json::value_t::number_unsigned:
      return got.is_number_unsigned() && got.get<std::uint64_t>() == want.get<std::uint64_t>() ? "" : at + ": unsigned differs";
    case json::value_t::number_integer:
      return got.is_number_integer() && !got.is_number_unsigned() && got.get<std::int64_t>() == want.get<std::int64_t>()
                 ? ""
                 : at + ": integer differs";
    case json::value_t::number_float:
      return got.kind() == JsonValue::Kind::real &&
                     std::bit_cast<std::uint64_t>(got.number()) == std::bit_cast<std::uint64_t>(want.get<double>())
                 ? ""
                 : at + ": double differs";
    case json::value_t::string: return got.is_string() && got.string() == want.get<std::string>() ? "" : at + ": string differs";
    case json::value_t::array: {
      if (!got.is_array() || got.size() != want.size()) return at + ": array size differs";
      for (std::size_t i = 0; i < want.size(); ++i)
        if (std::string d = compare(got[i], want[i], at + "/" + std::to_string(i)); !d.empty()) return d;
      return "";
    }
    case json::value_t::object: {
      if (!got.is_object()) return at + ": not an object";
      for (std::size_t i = 0; i < got.size(); ++i)  // every member's key (a repeated key: the last counts in both)
        if (!want.contains(std::string(got.members()[i].key))) return at + ": extra key " + std::string(got.members()[i].key);
      for (const auto& [k, v] : want.items()) {
        const JsonValue* g = got.find(k);
        if (!g) return at + ": missing key " + k;
        if (std::string d = compare(*g, v, at + "/" + k); !d.empty()) return d;
      }
      return "";
    }
    default: return at + ": unexpected type";
  }
}

/// Parses `text` both ways; a failure message, or "" when they agree.
std::string agree(const std::string& text) {
  const Reference want = reference(text);
  JsonDocument doc;
  const std::optional<JsonError> e = parseJson(text, doc, 1000);
  if (want.out_of_range) return "";  // documented difference (JsonParser::outOfRange)
  if (want.ok != !e.has_value())
    return "acceptance differs on [" + text + "]: nlohmann " + (want.ok ? "accepts" : "refuses") + ", Ossa " +
           (e ? "refuses: " + e->message : "accepts");
  if (!want.ok) return "";
  if (std::string d = compare(doc.root(), want.value); !d.empty()) return "value differs on [" + text + "] at " + d;
  return "";
}

TEST(GltfJson, HandWrittenTextsAgreeWithNlohmann) {
  const char* texts[] = {
      "{}", "[]", " [ ] ", "0", "-0", "1", "-1", "18446744073709551615", "18446744073709551616", "-9223372036854775808",
      "-9223372036854775809", "1.5", "-1.5e-3", "1E+2", "1e2", "0.1", "3.141592653589793238462643383279", "5e-324",
      "2.2250738585072011e-308", "1.7976931348623157e308", "123456789012345678901234567890", "true", "false", "null",
      R"("a")", R"("\"\\\/\b\f\n\r\t")", R"("\u0041\u00e9\u4e2d\ud83d\ude00")", R"("\u0000")", "\"caf\xC3\xA9\"",
      "\"\xF0\x9F\x98\x80\"", R"({"a":1,"b":[1,2,{"c":null}],"d":"x"})", R"({"a":1,"a":2})", "[1,[2,[3,[4]]]]",
      "\xEF\xBB\xBF{}", "{\"k\" : \r\n\t [ true , false ] }",
      // refused
      "", " ", "[", "]", "{", "}", "[1,]", "[,1]", "{\"a\":1,}", "{\"a\"}", "{\"a\" 1}", "{1:2}", "[1 2]", "01", "-", "1.",
      ".5", "1e", "1e+", "+1", "0x10", "NaN", "Infinity", "-Infinity", "tru", "nul", "falsey", "[true false]", "\"abc",
      "\"\\x\"", "\"\\u12\"", "\"\\uZZZZ\"", "\"\\ud800\"", "\"\\udc00\"", "\"\\ud800\\u0041\"", "\"a\tb\"", "\"a\nb\"",
      "\"\xC3\"", "\"\xC0\xAF\"", "\"\xED\xA0\x80\"", "\"\xF4\x90\x80\x80\"", "\"\xFF\"", "{} {}", "[] x", "// c\n{}",
      "{'a':1}", "[1,2]]", "\"\x7F\"",
  };
  for (const char* t : texts) EXPECT_EQ(agree(t), "") << t;
}

/// A random JSON document, written with random spacing.
class Generator {
 public:
  explicit Generator(std::uint32_t seed) : rng_(seed) {}

  std::string document() {
    std::string s;
    value(s, 0);
    return s;
  }

 private:
  std::mt19937 rng_;

  int pick(int n) { return static_cast<int>(rng_() % static_cast<unsigned>(n)); }
  void space(std::string& s) {
    static const char* ws[] = {"", "", "", " ", "\n", "\t ", "\r\n  "};
    s += ws[pick(7)];
  }
  void string(std::string& s) {
    static const char* parts[] = {"a", "Z", "9", " ", "\\\"", "\\\\", "\\/", "\\n", "\\t", "\\u00e9", "\\u4E2D", "\\ud83d\\ude00",
                                  "\xC3\xA9", "\xE4\xB8\xAD", "\xF0\x9F\x98\x80", "\\u0000", "~", "{", "]", ","};
    s += '"';
    for (int n = pick(8); n > 0; --n) s += parts[pick(20)];
    s += '"';
  }
  void number(std::string& s) {
    switch (pick(6)) {
      case 0: s += std::to_string(static_cast<int>(rng_() % 2000) - 1000); break;
      case 1: s += std::to_string(rng_()) + std::to_string(rng_()); break;  // up to 20 digits: some past 64 bits
      case 2: {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.17g", std::ldexp(static_cast<double>(rng_()) / 4294967296.0, pick(200) - 100));
        s += buf;
        break;
      }
      case 3: s += "-0." + std::to_string(rng_() % 100000) + "e" + std::to_string(pick(40) - 20); break;
      case 4: s += std::to_string(pick(10)) + "E+" + std::to_string(pick(30)); break;
      default: s += pick(2) ? "0" : "-0";
    }
  }
  void value(std::string& s, int depth) {
    space(s);
    const int kind = depth > 5 ? pick(5) : pick(7);
    switch (kind) {
      case 0: s += pick(2) ? "true" : "false"; break;
      case 1: s += "null"; break;
      case 2:
      case 3: number(s); break;
      case 4: string(s); break;
      case 5: {
        s += '[';
        for (int n = pick(5), i = 0; i < n; ++i) {
          if (i) s += ',';
          value(s, depth + 1);
        }
        space(s);
        s += ']';
        break;
      }
      default: {
        s += '{';
        for (int n = pick(5), i = 0; i < n; ++i) {
          if (i) s += ',';
          space(s);
          string(s);
          space(s);
          s += ':';
          value(s, depth + 1);
        }
        space(s);
        s += '}';
      }
    }
    space(s);
  }
};

TEST(GltfJson, RandomDocumentsGiveTheSameValues) {
  Generator g(7);
  for (int i = 0; i < 3000; ++i) {
    const std::string text = g.document();
    ASSERT_EQ(agree(text), "") << "document " << i;
  }
}

TEST(GltfJson, RandomMutationsAreAcceptedOrRefusedAlike) {
  Generator g(13);
  std::mt19937 rng(17);
  static const char bytes[] = "{}[]\",:\\-+.eE0123456789 \ntrufalsn\x80\xC3\xFF\x01";
  int refused = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string text = g.document();
    for (int m = 1 + static_cast<int>(rng() % 3); m > 0 && !text.empty(); --m) {
      const std::size_t at = rng() % text.size();
      switch (rng() % 3) {
        case 0: text.erase(at, 1); break;
        case 1: text.insert(at, 1, bytes[rng() % (sizeof bytes - 1)]); break;
        default: text[at] = bytes[rng() % (sizeof bytes - 1)];
      }
    }
    JsonDocument doc;
    refused += parseJson(text, doc, 1000) ? 1 : 0;
    ASSERT_EQ(agree(text), "") << "mutation " << i;
  }
  EXPECT_GT(refused, 5000);  // the mutations do break texts
}

TEST(GltfJson, ErrorsGiveLineColumnAndByte) {
  JsonDocument doc;
  const std::optional<JsonError> e = parseJson("{\n  \"a\": [1,\n  2 3]\n}", doc, 64);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->line, 3);
  EXPECT_EQ(e->column, 5);
  EXPECT_EQ(e->byte, 17u);
  EXPECT_NE(e->message.find("expected ',' or ']'"), std::string::npos) << e->message;
}

TEST(GltfJson, NestingPastTheLimitIsRefusedWithoutRecursingFurther) {
  JsonDocument doc;
  EXPECT_FALSE(parseJson(std::string(64, '[') + std::string(64, ']'), doc, 64));
  const std::optional<JsonError> e = parseJson(std::string(100000, '[') + std::string(100000, ']'), doc, 64);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->byte, 64u);
  EXPECT_NE(e->message.find("nested deeper than 64"), std::string::npos) << e->message;
}

TEST(GltfJson, NumbersBeyondDoubleBecomeInfinityOrZero) {
  JsonDocument doc;
  ASSERT_FALSE(parseJson("[1e999, -1e999, 1e-999, -1e-999]", doc, 64));
  const JsonValue& a = doc.root();
  EXPECT_TRUE(std::isinf(a[0].number()) && a[0].number() > 0);
  EXPECT_TRUE(std::isinf(a[1].number()) && a[1].number() < 0);
  EXPECT_EQ(a[2].number(), 0.0);
  EXPECT_TRUE(std::signbit(a[3].number()));
}

TEST(GltfJson, StringsWithoutEscapesPointIntoTheText) {
  const std::string text = R"({"plain": "abc", "escaped": "a\nb"})";
  JsonDocument doc;
  ASSERT_FALSE(parseJson(text, doc, 64));
  const std::string_view plain = doc.root()["plain"].string();
  EXPECT_EQ(plain, "abc");
  EXPECT_TRUE(plain.data() >= text.data() && plain.data() < text.data() + text.size());
  EXPECT_EQ(doc.root()["escaped"].string(), "a\nb");
  JsonDocument moved = std::move(doc);  // the tree and the decoded strings move with the document
  EXPECT_EQ(moved.root()["escaped"].string(), "a\nb");
  EXPECT_EQ(moved.root().find("missing"), nullptr);
}

}  // namespace
}  // namespace ossa::gltf
