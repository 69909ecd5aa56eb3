// The number parsers on character ranges (importers/collada/src/parse_numbers.hpp)
// and the chunked parallel parse of large texts, directly and through the importer.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "collada/collada_test_support.hpp"
#include "parse_numbers.hpp"

namespace ossa::test {
namespace {

namespace nb = collada::numbers;

/// A text with 8 zero bytes of padding after it (the parsers read whole words).
struct Padded {
  explicit Padded(std::string s) : text(std::move(s)) { storage = text + std::string(8, '\0'); }
  const char* begin() const { return storage.data(); }
  const char* end() const { return storage.data() + text.size(); }
  const char* limit() const { return storage.data() + storage.size(); }
  std::string text, storage;
};

std::vector<float> floatsOnce(const Padded& t, nb::Scan& s) {
  std::vector<float> v(nb::maxValues(t.begin(), t.end()));
  s = nb::scanFloats(t.begin(), t.end(), t.limit(), v.data(), v.size());
  v.resize(s.count);
  return v;
}
std::vector<float> floatsParallel(const Padded& t, unsigned threads, nb::Scan& s) {
  std::vector<float> v(nb::maxValues(t.begin(), t.end()));
  s = nb::parseFloatsParallel(t.begin(), t.end(), t.limit(), v.data(), threads, 0);
  v.resize(s.count);
  return v;
}

std::uint32_t bits(float f) {
  std::uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

/// A random decimal string of the kinds exporters write, and harder ones.
std::string randomFloatText(std::mt19937& rng) {
  char buf[96];
  const int kind = static_cast<int>(rng() % 8);
  if (kind < 6) {
    const float x = std::ldexp(std::uniform_real_distribution<float>(-1.0f, 1.0f)(rng), static_cast<int>(rng() % 80) - 40);
    const char* fmt[] = {"%g", "%.9g", "%.6e", "%f", "%.17g", "%.3f"};
    std::snprintf(buf, sizeof buf, fmt[kind], static_cast<double>(x));
    return buf;
  }
  // Up to 25 random digits with a point somewhere and maybe an exponent.
  std::string s = rng() % 2 ? "-" : "";
  const int digits = 1 + static_cast<int>(rng() % 25), point = static_cast<int>(rng() % (digits + 1));
  for (int i = 0; i < digits; ++i) {
    if (i == point) s += '.';
    s += static_cast<char>('0' + rng() % 10);
  }
  if (kind == 7) s += "e" + std::to_string(static_cast<int>(rng() % 60) - 30);
  return s;
}

TEST(ColladaNumbers, FloatsAreCorrectlyRoundedOnRandomStrings) {
  // The reference is std::from_chars (correctly rounded, as the parser was before
  // the fast paths): every bit must match, on 200 000 strings.
  std::mt19937 rng(2026);
  std::size_t checked = 0;
  for (int batch = 0; batch < 200; ++batch) {
    std::vector<std::string> tokens;
    std::string text;
    for (int i = 0; i < 1000; ++i) {
      std::string token = randomFloatText(rng);
      float f;
      if (std::from_chars(token.data(), token.data() + token.size(), f).ec != std::errc()) continue;  // overflow/underflow: tested elsewhere
      tokens.push_back(token);
      text += token + (i % 7 == 0 ? "\n" : " ");
    }
    Padded t(text);
    nb::Scan s;
    const std::vector<float> got = floatsOnce(t, s);
    ASSERT_EQ(s.bad, nullptr) << std::string(s.bad, std::strcspn(s.bad, " \n"));
    ASSERT_EQ(got.size(), tokens.size());
    for (std::size_t i = 0; i < tokens.size(); ++i) {
      float want = 0.0f;
      auto [ptr, ec] = std::from_chars(tokens[i].data(), tokens[i].data() + tokens[i].size(), want);
      ASSERT_EQ(ec, std::errc());
      ASSERT_EQ(ptr, tokens[i].data() + tokens[i].size());
      ASSERT_EQ(bits(got[i]), bits(want)) << tokens[i];
      ++checked;
    }
  }
  EXPECT_GT(checked, 190000u);
}

TEST(ColladaNumbers, SplitAtSpacesNeverCutsAToken) {
  std::mt19937 rng(7);
  for (int round = 0; round < 200; ++round) {
    std::string text;
    const int tokens = static_cast<int>(rng() % 40);
    for (int i = 0; i < tokens; ++i) text += std::string(rng() % 3, ' ') + std::to_string(rng() % 100000) + (rng() % 2 ? "\n" : " ");
    const std::size_t pieces = 1 + rng() % 8;
    const char* bounds[9];
    nb::splitAtSpaces(text.data(), text.data() + text.size(), pieces, bounds);
    EXPECT_EQ(bounds[0], text.data());
    EXPECT_EQ(bounds[pieces], text.data() + text.size());
    for (std::size_t i = 1; i < pieces; ++i) {
      EXPECT_LE(bounds[i - 1], bounds[i]);
      EXPECT_TRUE(bounds[i] == text.data() + text.size() || nb::isSpace(*bounds[i])) << "cut inside a token";
    }
  }
}

TEST(ColladaNumbers, PiecesGiveTheSameValuesWhereverTheCutFalls) {
  // Leading spaces move the cut across every character of the tokens around it.
  const std::string body = "1.5 -2.25e3 3 0.1 123456789012345678901 7e-3 -0 8388608.5 42,5 1234567.1234567 ";
  for (int lead = 0; lead < 80; ++lead) {
    Padded t(std::string(static_cast<std::size_t>(lead), ' ') + body + body);
    nb::Scan one, par;
    const std::vector<float> a = floatsOnce(t, one);
    for (unsigned threads = 2; threads <= 8; ++threads) {
      const std::vector<float> b = floatsParallel(t, threads, par);
      ASSERT_EQ(par.bad, nullptr);
      ASSERT_EQ(a.size(), b.size()) << "lead " << lead << " threads " << threads;
      for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(bits(a[i]), bits(b[i])) << "value " << i;
      EXPECT_TRUE(par.comma);  // "42,5" (a decimal comma), in whichever piece it lands
    }
  }
}

TEST(ColladaNumbers, TheEarliestBadTokenWinsAcrossPieces) {
  std::string text;
  for (int i = 0; i < 2000; ++i) text += std::to_string(i) + ".25 ";
  const std::size_t second = text.size() * 3 / 4, first = text.size() / 8;
  text.replace(text.find(' ', second) + 1, 3, "1x5");  // a bad token in the second half
  {
    Padded t(text);
    nb::Scan s;
    floatsParallel(t, 2, s);
    ASSERT_NE(s.bad, nullptr);
    EXPECT_EQ(std::string(s.bad, 3), "1x5");
    EXPECT_FALSE(s.nonfinite);
    nb::Scan once;
    floatsOnce(t, once);
    EXPECT_EQ(s.bad - t.begin(), once.bad - t.begin());
    EXPECT_EQ(s.count, once.count);
  }
  text.insert(text.find(' ', first) + 1, "nan ");  // and an earlier one in the first half: it wins
  Padded t(text);
  nb::Scan s;
  floatsParallel(t, 2, s);
  ASSERT_NE(s.bad, nullptr);
  EXPECT_EQ(std::string(s.bad, 3), "nan");
  EXPECT_TRUE(s.nonfinite);
}

TEST(ColladaNumbers, IntegersInPiecesMatchOneScan) {
  std::mt19937 rng(99);
  std::string text;
  for (int i = 0; i < 5000; ++i) text += std::to_string(static_cast<std::int64_t>(rng()) - (i % 3 == 0 ? 1ll << 31 : 0)) + " ";
  text += "123456789012345678 -9223372036854775808 ";
  Padded t(text);
  std::vector<std::int64_t> a(nb::maxValues(t.begin(), t.end())), b(a.size());
  const nb::Scan one = nb::scanInts(t.begin(), t.end(), t.limit(), a.data(), a.size());
  for (unsigned threads = 2; threads <= 8; ++threads) {
    const nb::Scan par = nb::parseIntsParallel(t.begin(), t.end(), t.limit(), b.data(), threads, 0);
    ASSERT_EQ(par.bad, nullptr);
    ASSERT_EQ(par.count, one.count);
    for (std::size_t i = 0; i < one.count; ++i) ASSERT_EQ(a[i], b[i]);
  }
  EXPECT_EQ(a[one.count - 1], INT64_MIN);
  Padded bad(text + " 99999999999999999999 1");  // out of range, in the last piece
  const nb::Scan s = nb::parseIntsParallel(bad.begin(), bad.end(), bad.limit(), b.data(), 4, 0);
  ASSERT_NE(s.bad, nullptr);
  EXPECT_EQ(std::string(s.bad, 20), "99999999999999999999");
  EXPECT_EQ(s.count, one.count);
}

// ---- through the importer: texts above the parallel threshold -------------

/// A triangle soup of `n` triangles, one position per corner, big enough that
/// its float_array and <p> are parsed in pieces (one value or index a line).
std::string largeSoup(int n, std::vector<float>* values = nullptr) {
  std::mt19937 rng(5);
  std::string floats, p;
  char buf[48];
  for (int i = 0; i < 9 * n; ++i) {
    const float x = std::ldexp(std::uniform_real_distribution<float>(-1.0f, 1.0f)(rng), static_cast<int>(rng() % 12) - 6);
    std::snprintf(buf, sizeof buf, i % 2 ? "%.9g\n" : "%g\n", static_cast<double>(x));
    floats += buf;
    if (values) values->push_back(std::strtof(buf, nullptr));
  }
  for (int i = 0; i < 3 * n; ++i) p += std::to_string(i) + "\n";
  return doc("<library_geometries><geometry id=\"g\"><mesh>\n<source id=\"pos\"><float_array id=\"pa\" count=\"" +
             std::to_string(9 * n) + "\">\n" + floats + "</float_array><technique_common><accessor source=\"#pa\" count=\"" +
             std::to_string(3 * n) + "\" stride=\"3\"/></technique_common></source>\n"
             "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#pos\"/></vertices>\n<triangles count=\"" +
             std::to_string(n) + "\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>\n" + p +
             "</p></triangles></mesh></geometry></library_geometries>\n"
             "<library_visual_scenes><visual_scene id=\"s\"><node id=\"n\"><instance_geometry url=\"#g\"/></node></visual_scene>"
             "</library_visual_scenes><scene><instance_visual_scene url=\"#s\"/></scene>");
}

ImportOptions threads(int n) {
  ImportOptions o;
  o.parse_threads = n;
  return o;
}

TEST(ColladaNumbers, LargeTextsImportTheSameOnOneAndTwoThreads) {
  std::vector<float> values;
  const std::string text = largeSoup(20000, &values);  // ~1.3 MB of floats, ~400 KB of indices
  const auto path = writeFixture(text);
  auto one = importFile(path, threads(1));
  auto two = importFile(path, threads(2));
  ASSERT_TRUE(one.ok()) << one.error().str();
  ASSERT_TRUE(two.ok()) << two.error().str();
  const MeshData& a = one->meshes.at(0);
  const MeshData& b = two->meshes.at(0);
  ASSERT_EQ(a.positions.size(), 60000u);
  ASSERT_EQ(a.positions.size(), b.positions.size());
  EXPECT_EQ(a.indices, b.indices);
  for (std::size_t i = 0; i < a.positions.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(bits(a.positions[i][k]), bits(b.positions[i][k])) << i;
      ASSERT_EQ(bits(a.positions[i][k]), bits(values[3 * i + static_cast<std::size_t>(k)])) << i;  // strtof's value
    }
}

TEST(ColladaNumbers, AnErrorInTheSecondPieceReportsItsLine) {
  const std::string good = largeSoup(20000);
  // One value or index a line: break a float and an index near their texts' ends.
  for (const char* where : {"</float_array>", "</p>"}) {
    std::string text = good;
    const std::size_t close = text.find(where);
    const std::size_t line_start = text.rfind('\n', text.rfind('\n', close - 1) - 1) + 1;  // the second-last line of the text
    text.insert(line_start, "oops");
    int line = 1;
    for (std::size_t i = 0; i < line_start; ++i) line += text[i] == '\n';
    for (int n : {1, 2}) {
      auto r = importText(text, threads(n));
      ASSERT_FALSE(r.ok()) << where;
      EXPECT_EQ(r.error().line, line) << where << " on " << n << " threads: " << r.error().str();
      EXPECT_NE(r.error().message.find("'oops"), std::string::npos) << r.error().str();
    }
  }
}

TEST(ColladaNumbers, EarliestOfTwoErrorsIsReportedOnTwoThreads) {
  std::string text = largeSoup(20000);
  const std::size_t open = text.find("<float_array"), close = text.find("</float_array>");
  const std::size_t late = text.rfind('\n', close - 1 - 10) + 1, early = text.find('\n', open + (close - open) / 4) + 1;
  text.insert(late, "late");
  text.insert(early, "early");
  int line = 1;
  for (std::size_t i = 0; i < early; ++i) line += text[i] == '\n';
  auto r = importText(text, threads(2));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().line, line) << r.error().str();
  EXPECT_NE(r.error().message.find("'early"), std::string::npos) << r.error().str();
}

}  // namespace
}  // namespace ossa::test
