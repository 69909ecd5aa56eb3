#include "ossa/assets/triangulate.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace ossa {
namespace {

/// Signed area of triangle (a, b, c) in the z = 0 plane (positive: counter-clockwise).
float area(vec3 a, vec3 b, vec3 c) { return 0.5f * glm::cross(b - a, c - a).z; }

struct Square {
  float x0, y0, x1, y1;
  bool contains(vec3 p) const { return p.x > x0 && p.x < x1 && p.y > y0 && p.y < y1; }
};

std::vector<vec3> ring(Square s, bool ccw) {
  std::vector<vec3> r = {{s.x0, s.y0, 0}, {s.x1, s.y0, 0}, {s.x1, s.y1, 0}, {s.x0, s.y1, 0}};
  if (!ccw) std::reverse(r.begin(), r.end());
  return r;
}

/// Checks every triangle is counter-clockwise with positive area, and returns the total area.
float checkTriangles(const std::vector<vec3>& pts, const std::vector<std::uint32_t>& tris, const std::vector<Square>& holes) {
  EXPECT_EQ(tris.size() % 3, 0u);
  float total = 0.0f;
  for (std::size_t t = 0; t + 2 < tris.size(); t += 3) {
    for (int k = 0; k < 3; ++k) EXPECT_LT(tris[t + static_cast<std::size_t>(k)], pts.size());
    const vec3 a = pts[tris[t]], b = pts[tris[t + 1]], c = pts[tris[t + 2]];
    const float ar = area(a, b, c);
    EXPECT_GE(ar, 0.0f) << "triangle " << t / 3 << " is clockwise";
    total += ar;
    const vec3 g = (a + b + c) / 3.0f;
    for (const Square& h : holes) EXPECT_FALSE(h.contains(g)) << "triangle " << t / 3 << " covers a hole";
  }
  return total;
}

TEST(Triangulate, ConcaveCombKeepsItsTeeth) {
  // A comb: base 5 x 1, three teeth of height 2 at x in [0,1], [2,3], [4,5].
  std::vector<vec3> pts = {{0, 0, 0}, {5, 0, 0}, {5, 3, 0}, {4, 3, 0}, {4, 1, 0}, {3, 1, 0},
                           {3, 3, 0}, {2, 3, 0}, {2, 1, 0}, {1, 1, 0}, {1, 3, 0}, {0, 3, 0}};
  std::vector<std::uint32_t> tris;
  triangulatePolygon(pts, tris);
  EXPECT_EQ(tris.size(), 3 * (pts.size() - 2));
  EXPECT_NEAR(checkTriangles(pts, tris, {{1, 1, 2, 3}, {3, 1, 4, 3}}), 5.0f + 3.0f * 2.0f, 1e-4f);
}

/// Twice the signed area of a polygon in z = 0 (shoelace).
float shoelace(const std::vector<vec3>& p) {
  float a = 0.0f;
  for (std::size_t i = 0; i < p.size(); ++i) a += p[i].x * p[(i + 1) % p.size()].y - p[(i + 1) % p.size()].x * p[i].y;
  return 0.5f * a;
}

TEST(Triangulate, QuadsConvexAndConcaveAtEveryCorner) {
  // A convex quad, then a dart whose reflex corner is corner k, for k = 0..3:
  // the cut must be the diagonal from the reflex corner.
  const std::vector<vec3> convex = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}};
  const std::vector<vec3> dart = {{1, 0.5f, 0}, {2, 0, 0}, {1, 2, 0}, {0, 0, 0}};  // corner 0 reflex, counter-clockwise
  std::vector<std::vector<vec3>> quads = {convex};
  for (std::size_t k = 0; k < 4; ++k) {
    std::vector<vec3> q(4);
    for (std::size_t i = 0; i < 4; ++i) q[(i + k) % 4] = dart[i];
    quads.push_back(q);
  }
  for (std::size_t i = 0; i < quads.size(); ++i) {
    std::vector<std::uint32_t> tris;
    triangulatePolygon(quads[i], tris);
    ASSERT_EQ(tris.size(), 6u) << "quad " << i;
    EXPECT_NEAR(checkTriangles(quads[i], tris, {}), shoelace(quads[i]), 1e-5f) << "quad " << i << " covers outside itself";
  }
  // The convex quad is cut as ear clipping from corner 0 cuts it.
  std::vector<std::uint32_t> tris;
  triangulatePolygon(convex, tris);
  EXPECT_EQ(tris, (std::vector<std::uint32_t>{3, 0, 1, 1, 2, 3}));
}

TEST(Triangulate, DegeneratePolygonIsFanned) {
  std::vector<vec3> pts = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  std::vector<std::uint32_t> tris;
  triangulatePolygon(pts, tris);
  EXPECT_EQ(tris, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));
}

TEST(Triangulate, SquareWithAHoleEitherWinding) {
  for (bool holeCcw : {false, true}) {
    std::vector<vec3> pts = ring({0, 0, 4, 4}, true);
    std::vector<vec3> hole = ring({1, 1, 3, 3}, holeCcw);
    pts.insert(pts.end(), hole.begin(), hole.end());
    const std::vector<std::uint32_t> sizes = {4, 4};
    std::vector<std::uint32_t> tris;
    PolygonTriangulator t;
    ASSERT_TRUE(t.polygonWithHoles(pts, sizes, tris)) << "hole ccw " << holeCcw;
    // An annulus of 8 corners, one bridge: 8 + 2 - 2 = 8 triangles.
    EXPECT_EQ(tris.size(), 3u * 8u);
    EXPECT_NEAR(checkTriangles(pts, tris, {{1, 1, 3, 3}}), 16.0f - 4.0f, 1e-4f) << "hole ccw " << holeCcw;
  }
}

TEST(Triangulate, TwoHolesInAConcaveOuterRing) {
  // An L-shaped outer ring with one hole in each arm.
  std::vector<vec3> pts = {{0, 0, 0}, {6, 0, 0}, {6, 2, 0}, {2, 2, 0}, {2, 6, 0}, {0, 6, 0}};
  std::vector<vec3> h1 = ring({3, 0.5f, 5, 1.5f}, false), h2 = ring({0.5f, 3, 1.5f, 5}, false);
  pts.insert(pts.end(), h1.begin(), h1.end());
  pts.insert(pts.end(), h2.begin(), h2.end());
  const std::vector<std::uint32_t> sizes = {6, 4, 4};
  std::vector<std::uint32_t> tris;
  PolygonTriangulator t;
  ASSERT_TRUE(t.polygonWithHoles(pts, sizes, tris));
  const float outer = 6 * 2 + 2 * 4;
  EXPECT_NEAR(checkTriangles(pts, tris, {{3, 0.5f, 5, 1.5f}, {0.5f, 3, 1.5f, 5}}), outer - 2.0f - 2.0f, 1e-4f);
}

TEST(Triangulate, HoleInAPlaneOtherThanXy) {
  // The same annulus in the x-z plane, wound so the normal is +Y: triangles keep that winding.
  std::vector<vec3> pts;
  for (vec3 p : ring({0, 0, 4, 4}, true)) pts.push_back({p.x, 0, -p.y});
  for (vec3 p : ring({1, 1, 3, 3}, false)) pts.push_back({p.x, 0, -p.y});
  std::vector<std::uint32_t> tris;
  PolygonTriangulator t;
  ASSERT_TRUE(t.polygonWithHoles(pts, std::vector<std::uint32_t>{4, 4}, tris));
  float total = 0.0f;
  for (std::size_t i = 0; i < tris.size(); i += 3) {
    const vec3 n = glm::cross(pts[tris[i + 1]] - pts[tris[i]], pts[tris[i + 2]] - pts[tris[i]]);
    EXPECT_GE(n.y, 0.0f);
    total += 0.5f * n.y;
  }
  EXPECT_NEAR(total, 12.0f, 1e-4f);
}

TEST(Triangulate, HolesThatCannotBeCutFallBackToTheOuterRing) {
  std::vector<vec3> pts = ring({0, 0, 4, 4}, true);
  pts.push_back({1, 1, 0});
  pts.push_back({2, 1, 0});  // a "hole" of two corners
  std::vector<std::uint32_t> tris;
  PolygonTriangulator t;
  EXPECT_FALSE(t.polygonWithHoles(pts, std::vector<std::uint32_t>{4, 2}, tris));
  EXPECT_EQ(tris.size(), 6u);
  EXPECT_NEAR(checkTriangles(pts, tris, {}), 16.0f, 1e-4f);
  // Ring sizes that do not add up to the points: also the outer ring only.
  tris.clear();
  EXPECT_FALSE(t.polygonWithHoles(pts, std::vector<std::uint32_t>{4, 3}, tris));
  EXPECT_EQ(tris.size(), 6u);
}

TEST(Triangulate, OneTriangulatorServesManyPolygons) {
  PolygonTriangulator t;
  std::vector<std::uint32_t> tris;
  for (int i = 0; i < 3; ++i) {
    std::vector<vec3> pts = ring({0, 0, 1.0f + static_cast<float>(i), 1}, true);
    tris.clear();
    t.polygon(pts, tris);
    EXPECT_NEAR(checkTriangles(pts, tris, {}), 1.0f + static_cast<float>(i), 1e-5f);
  }
}

}  // namespace
}  // namespace ossa
