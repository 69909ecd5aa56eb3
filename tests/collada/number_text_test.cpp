// Numbers from element text (importers/collada/src/number_text.cpp): counts,
// errors with the line of the bad number, the streaming IntReader, count
// attributes, decimal commas. The primitives are in parse_numbers_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "collada/doc_test_support.hpp"

namespace ossa::test {
namespace {

/// A document whose <library_nodes> holds `body` (elements with numbers).
LoadedDoc numbers(const std::string& body, int threads = 1) { return LoadedDoc(doc("<library_nodes>\n" + body + "\n</library_nodes>"), "numbers.dae", threads); }

TEST(ColladaNumberText, FloatsWithTheDeclaredCount) {
  LoadedDoc d = numbers("<float_array count=\"4\"> 1 -2.5\n3e2\t0.125 </float_array>");
  ASSERT_TRUE(d.status.ok());
  std::vector<float> v;
  ASSERT_TRUE(collada::parseFloats(d.doc, d.find("float_array"), 4, v).ok());
  EXPECT_EQ(v, (std::vector<float>{1.0f, -2.5f, 300.0f, 0.125f}));
  Status wrong = collada::parseFloats(d.doc, d.find("float_array"), 5, v);
  ASSERT_FALSE(wrong.ok());
  EXPECT_EQ(wrong.error().code, Errc::invalid_data);
  EXPECT_NE(wrong.error().message.find("count=5 but the element holds 4 values"), std::string::npos) << wrong.error().message;
}

TEST(ColladaNumberText, BadAndNonFiniteFloatsNameTheirLine) {
  LoadedDoc d = numbers("<float_array>1 2\n3 x4 5</float_array>\n<float_array>1\n\nnan</float_array>");
  ASSERT_TRUE(d.status.ok());
  std::vector<float> v;
  pugi::xml_node first = d.find("float_array");
  Status bad = collada::parseFloats(d.doc, first, -1, v);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, Errc::parse);
  EXPECT_NE(bad.error().message.find("not a valid floating-point number: 'x4'"), std::string::npos) << bad.error().message;
  EXPECT_EQ(bad.error().line, 6) << "the line of the bad number, not of the element";
  Status nan = collada::parseFloats(d.doc, first.next_sibling(), -1, v);
  ASSERT_FALSE(nan.ok());
  EXPECT_EQ(nan.error().code, Errc::invalid_data);
  EXPECT_NE(nan.error().message.find("NaN or infinite number"), std::string::npos) << nan.error().message;
  EXPECT_EQ(nan.error().line, 9);
}

TEST(ColladaNumberText, DecimalCommaIsReadAndWarned) {
  LoadedDoc d = numbers("<float_array>1,5 2</float_array>");
  ASSERT_TRUE(d.status.ok());
  std::vector<float> v;
  ASSERT_TRUE(collada::parseFloats(d.doc, d.find("float_array"), 2, v).ok());
  EXPECT_EQ(v, (std::vector<float>{1.5f, 2.0f}));
  ASSERT_EQ(d.doc.warnings.size(), 1u);
  EXPECT_NE(d.doc.warnings[0].find("decimal comma"), std::string::npos);
}

TEST(ColladaNumberText, IntsNegativeAndMalformed) {
  LoadedDoc d = numbers("<p>0 -1 2147483648 -9000000000</p><p>1 2 3.5</p>");
  ASSERT_TRUE(d.status.ok());
  std::vector<std::int64_t> v;
  pugi::xml_node p = d.find("p");
  ASSERT_TRUE(collada::parseInts(d.doc, p, 4, v).ok());
  EXPECT_EQ(v, (std::vector<std::int64_t>{0, -1, 2147483648ll, -9000000000ll}));
  Status bad = collada::parseInts(d.doc, p.next_sibling(), -1, v);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("not a valid integer number"), std::string::npos) << bad.error().message;
}

TEST(ColladaNumberText, IntReaderStreamsInPiecesOnOneAndTwoThreads) {
  // A text well past the parallel threshold, read in odd-sized pieces.
  std::string text;
  const std::int64_t n = 200'000;
  for (std::int64_t i = 0; i < n; ++i) text += std::to_string(i * 7 - 3) + (i % 10 == 9 ? "\n" : " ");
  for (int threads : {1, 2}) {
    LoadedDoc d = numbers("<p>" + text + "</p>", threads);
    ASSERT_TRUE(d.status.ok());
    collada::IntReader reader(d.doc, d.find("p"));
    std::vector<std::int64_t> all, piece(997);
    std::size_t got = piece.size();
    while (got == piece.size()) {
      ASSERT_TRUE(reader.read(piece.data(), piece.size(), got).ok());
      all.insert(all.end(), piece.begin(), piece.begin() + static_cast<std::ptrdiff_t>(got));
    }
    ASSERT_EQ(all.size(), static_cast<std::size_t>(n)) << threads << " threads";
    for (std::int64_t i = 0; i < n; i += 4999) EXPECT_EQ(all[static_cast<std::size_t>(i)], i * 7 - 3);
    EXPECT_EQ(reader.consumed(), static_cast<std::size_t>(n));
    auto total = reader.total();
    ASSERT_TRUE(total.ok());
    EXPECT_EQ(*total, static_cast<std::size_t>(n));
  }
}

TEST(ColladaNumberText, IntReaderTotalCountsWhatIsLeft) {
  LoadedDoc d = numbers("<p>1 2 3 4 5 6 7</p>");
  ASSERT_TRUE(d.status.ok());
  collada::IntReader reader(d.doc, d.find("p"));
  std::int64_t two[2];
  std::size_t got = 0;
  ASSERT_TRUE(reader.read(two, 2, got).ok());
  EXPECT_EQ(got, 2u);
  EXPECT_EQ(two[1], 2);
  auto total = reader.total();
  ASSERT_TRUE(total.ok());
  EXPECT_EQ(*total, 7u);
}

TEST(ColladaNumberText, NamesAndTheirCount) {
  LoadedDoc d = numbers("<Name_array count=\"3\">hip  knee\n foot</Name_array>");
  ASSERT_TRUE(d.status.ok());
  std::vector<std::string_view> names;
  ASSERT_TRUE(collada::parseNames(d.doc, d.find("Name_array"), 3, names).ok());
  EXPECT_EQ(names, (std::vector<std::string_view>{"hip", "knee", "foot"}));
  Status absurd = collada::parseNames(d.doc, d.find("Name_array"), 1000, names);
  ASSERT_FALSE(absurd.ok());
  EXPECT_NE(absurd.error().message.find("holds at most"), std::string::npos) << absurd.error().message;
}

TEST(ColladaNumberText, CountAttributes) {
  LoadedDoc d = numbers("<a count=\"12\"/><b count=\"-3\"/><c count=\"1e3\"/><d count=\"99999999999999999999\"/><e/>");
  ASSERT_TRUE(d.status.ok());
  auto ok = collada::countAttr(d.doc, d.find("a"), "count", -1, 100);
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(*ok, 12);
  auto over = collada::countAttr(d.doc, d.find("a"), "count", -1, 10);
  ASSERT_FALSE(over.ok());
  EXPECT_NE(over.error().message.find("larger than the file can describe"), std::string::npos);
  auto negative = collada::countAttr(d.doc, d.find("b"), "count", -1, 100);
  ASSERT_FALSE(negative.ok());
  EXPECT_NE(negative.error().message.find("is negative"), std::string::npos);
  auto notInt = collada::countAttr(d.doc, d.find("c"), "count", -1, 100);
  ASSERT_FALSE(notInt.ok());
  EXPECT_EQ(notInt.error().code, Errc::parse);
  EXPECT_FALSE(collada::countAttr(d.doc, d.find("d"), "count", -1, 100).ok()) << "past int64";
  auto absent = collada::countAttr(d.doc, d.find("e"), "count", 7, 100);
  ASSERT_TRUE(absent.ok());
  EXPECT_EQ(*absent, 7);
}

TEST(ColladaNumberText, LooseFloatsAndRowMajorMatrices) {
  float f = 0.0f;
  EXPECT_TRUE(collada::parseLooseFloat(" 0,01 ", f));
  EXPECT_FLOAT_EQ(f, 0.01f);
  EXPECT_TRUE(collada::parseLooseFloat("+2.5", f));
  EXPECT_FLOAT_EQ(f, 2.5f);
  EXPECT_FALSE(collada::parseLooseFloat("", f));
  EXPECT_FALSE(collada::parseLooseFloat("1 2", f));
  EXPECT_FALSE(collada::parseLooseFloat("inf", f));
  const float v[16] = {1, 0, 0, 5, 0, 1, 0, 6, 0, 0, 1, 7, 0, 0, 0, 1};
  const mat4 m = collada::rowMajor(v);
  EXPECT_EQ(m[3], vec4(5, 6, 7, 1)) << "the translation is the last column";
}

}  // namespace
}  // namespace ossa::test
