// FileBuffer::discard: a parsed large number text's pages go back to the kernel
// (peak memory, docs/performance.md); what is still read stays intact.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "collada/collada_test_support.hpp"
#include "collada_internal.hpp"

namespace ossa::test {
namespace {

TEST(ColladaFileBuffer, DiscardZeroesOnlyTheWholePagesInside) {
  collada::FileBuffer b;
  constexpr std::size_t kSize = std::size_t(5) << 20;  // mapped (2 MiB or more)
  b.allocate(kSize);
  std::memset(b.data(), 'x', kSize);
  char* begin = b.data() + 4096 + 100;  // inside page 1
  char* end = b.data() + 3 * 4096 + 7;  // inside page 3
  b.discard(begin, end);
  EXPECT_EQ(b.data()[4096 + 4095], 'x') << "page 1 is only partly inside: kept";
  EXPECT_EQ(b.data()[2 * 4096], '\0') << "page 2 is wholly inside: handed back, reads zero";
  EXPECT_EQ(b.data()[2 * 4096 + 4095], '\0');
  EXPECT_EQ(b.data()[3 * 4096], 'x') << "page 3 is only partly inside: kept";
  EXPECT_EQ(b.data()[kSize - 1], 'x');
  b.discard(b.data() + 10, b.data() + 20);  // less than a page: nothing
  EXPECT_EQ(b.data()[15], 'x');
  b.discard(b.data() - 4096, b.data() + 8192);  // not inside the buffer: nothing
  EXPECT_EQ(b.data()[4095], 'x');
}

TEST(ColladaFileBuffer, ABufferOnTheHeapDiscardsNothing) {
  collada::FileBuffer b;
  b.allocate(64 << 10);  // below 2 MiB: new[]
  std::memset(b.data(), 'y', 64 << 10);
  b.discard(b.data(), b.data() + (64 << 10));
  EXPECT_EQ(b.data()[8192], 'y');
}

/// A file over 2 MiB whose one large position source is read by two geometries:
/// the source is parsed once and its text discarded, and both meshes still get it.
TEST(ColladaFileBuffer, ALargeSourceReadByTwoGeometriesGivesBothItsValues) {
  constexpr int kTriangles = 40000;  // ~2.7 MB of floats
  std::mt19937 rng(9);
  std::string floats, p;
  std::vector<float> values;
  char buf[48];
  for (int i = 0; i < 9 * kTriangles; ++i) {
    std::snprintf(buf, sizeof buf, "%.7g\n", static_cast<double>(std::uniform_real_distribution<float>(-2.0f, 2.0f)(rng)));
    floats += buf;
    values.push_back(std::strtof(buf, nullptr));
  }
  for (int i = 0; i < 3 * kTriangles; ++i) p += std::to_string(i) + " ";
  auto geometry = [&](const std::string& id) {
    return "<geometry id=\"" + id + "\"><mesh>\n<vertices id=\"" + id + "-v\"><input semantic=\"POSITION\" source=\"#pos\"/></vertices>\n"
           "<triangles count=\"" + std::to_string(kTriangles) + "\"><input semantic=\"VERTEX\" source=\"#" + id +
           "-v\" offset=\"0\"/><p>" + p + "</p></triangles></mesh></geometry>\n";
  };
  const std::string text = doc(
      "<library_geometries><geometry id=\"g0\"><mesh>\n<source id=\"pos\"><float_array id=\"pa\" count=\"" +
      std::to_string(9 * kTriangles) + "\">\n" + floats + "</float_array><technique_common><accessor source=\"#pa\" count=\"" +
      std::to_string(3 * kTriangles) + "\" stride=\"3\"/></technique_common></source>\n"
      "<vertices id=\"g0-v\"><input semantic=\"POSITION\" source=\"#pos\"/></vertices>\n<triangles count=\"" +
      std::to_string(kTriangles) + "\"><input semantic=\"VERTEX\" source=\"#g0-v\" offset=\"0\"/><p>" + p +
      "</p></triangles></mesh></geometry>\n" + geometry("g1") +
      "</library_geometries>\n<library_visual_scenes><visual_scene id=\"s\"><node id=\"a\"><instance_geometry url=\"#g0\"/></node>"
      "<node id=\"b\"><instance_geometry url=\"#g1\"/></node><node id=\"c\"><instance_geometry url=\"#g0\"/></node>"
      "</visual_scene></library_visual_scenes><scene><instance_visual_scene url=\"#s\"/></scene>");
  ASSERT_GT(text.size(), std::size_t(2) << 20);
  auto r = importText(text);
  ASSERT_TRUE(r.ok()) << r.error().str();
  ASSERT_GE(r->meshes.size(), 2u);
  for (const MeshData& m : r->meshes) {
    ASSERT_EQ(m.positions.size(), std::size_t(3 * kTriangles));
    for (std::size_t i = 0; i < m.positions.size(); ++i)
      for (int k = 0; k < 3; ++k) ASSERT_EQ(m.positions[i][k], values[3 * i + std::size_t(k)]) << i;
  }
}

}  // namespace
}  // namespace ossa::test
