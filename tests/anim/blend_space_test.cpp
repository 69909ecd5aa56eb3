// Blend-space weights: 1-D neighbours and clamping, 2-D barycentric weights,
// the nearest hull point outside, and the Delaunay triangulation.
#include "ossa/anim/blend_space.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace ossa::anim {
namespace {

std::vector<float> weights1D(float x) {
  const std::vector<float> points = {0.0f, 1.4f, 4.0f};
  std::vector<float> w(3, -1.0f);
  blendWeights1D(points, x, w);
  return w;
}

void expectWeights(const std::vector<float>& got, const std::vector<float>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-6f) << "weight " << i;
}

TEST(BlendSpace, Weights1DAtBetweenAndBeyondThePoints) {
  expectWeights(weights1D(0.0f), {1, 0, 0});
  expectWeights(weights1D(1.4f), {0, 1, 0});
  expectWeights(weights1D(4.0f), {0, 0, 1});
  expectWeights(weights1D(0.7f), {0.5f, 0.5f, 0});
  expectWeights(weights1D(1.4f + 2.6f * 0.25f), {0, 0.75f, 0.25f});
  expectWeights(weights1D(-3.0f), {1, 0, 0});  // clamped below
  expectWeights(weights1D(9.0f), {0, 0, 1});   // clamped above
  expectWeights(weights1D(std::nanf("")), {1, 0, 0});
}

std::vector<float> weights2D(const std::vector<vec2>& points, vec2 x) {
  const std::vector<BlendTriangle> tris = triangulate(points);
  std::vector<float> w(points.size(), -1.0f);
  blendWeights2D(points, tris, axisScale(points), x, w);
  return w;
}

// Direction x speed: a centre (idle) and four around it, axes of different extent.
const std::vector<vec2> kPlus = {{0, 0}, {-1, 2}, {1, 2}, {-1, -2}, {1, -2}};

TEST(BlendSpace, Weights2DSumToOneReproduceTheirPointAndAreBarycentric) {
  ASSERT_EQ(triangulate(kPlus).size(), 4u);
  for (std::size_t i = 0; i < kPlus.size(); ++i) {
    std::vector<float> want(kPlus.size(), 0.0f);
    want[i] = 1.0f;
    expectWeights(weights2D(kPlus, kPlus[i]), want);
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> ux(-1, 1), uy(-2, 2);
  for (int k = 0; k < 200; ++k) {
    const vec2 x(ux(rng), uy(rng));
    const std::vector<float> w = weights2D(kPlus, x);
    float sum = 0.0f;
    vec2 back(0.0f);
    int nonzero = 0;
    for (std::size_t i = 0; i < w.size(); ++i) {
      EXPECT_GE(w[i], 0.0f);
      sum += w[i];
      back += w[i] * kPlus[i];
      nonzero += w[i] > 0.0f;
    }
    EXPECT_NEAR(sum, 1.0f, 1e-5f);
    EXPECT_LT(glm::distance(back, x), 1e-4f) << "the weights reproduce the point inside the hull";
    EXPECT_LE(nonzero, 3);
  }
}

TEST(BlendSpace, Weights2DOutsideTheHullTakeTheNearestHullPoint) {
  const std::vector<vec2> square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  expectWeights(weights2D(square, {3, 0.5f}), {0, 0.5f, 0.5f, 0});  // right of the edge (1,0)-(1,1)
  expectWeights(weights2D(square, {-2, -2}), {1, 0, 0, 0});         // beyond the corner (0,0)
  expectWeights(weights2D(square, {0.25f, 5}), {0, 0, 0.25f, 0.75f});
}

TEST(BlendSpace, TriangulationIsDelaunayAndRejectsCollinearPoints) {
  EXPECT_TRUE(triangulate(std::vector<vec2>{{0, 0}, {1, 1}, {2, 2}, {3, 3}}).empty());
  EXPECT_TRUE(triangulate(std::vector<vec2>{{0, 0}, {1, 1}}).empty());
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  std::vector<vec2> pts = {{0, 0}, {1, 1}};  // extent 1 on both axes: the scaled space is this one
  for (int i = 0; i < 18; ++i) pts.emplace_back(u(rng), u(rng));
  const std::vector<BlendTriangle> tris = triangulate(pts);
  ASSERT_FALSE(tris.empty());
  for (const BlendTriangle& t : tris) {
    const glm::dvec2 a = pts[t[0]], b = pts[t[1]], c = pts[t[2]];
    EXPECT_GT(signedArea2(pts[t[0]], pts[t[1]], pts[t[2]], vec2(1)), 0.0f) << "counter-clockwise";
    for (std::size_t i = 0; i < pts.size(); ++i) {  // no point strictly inside a circumcircle
      if (i == t[0] || i == t[1] || i == t[2]) continue;
      const glm::dvec2 d = glm::dvec2(pts[i]);
      const glm::dvec2 ad = a - d, bd = b - d, cd = c - d;
      const double det = (ad.x * ad.x + ad.y * ad.y) * (bd.x * cd.y - cd.x * bd.y) -
                         (bd.x * bd.x + bd.y * bd.y) * (ad.x * cd.y - cd.x * ad.y) +
                         (cd.x * cd.x + cd.y * cd.y) * (ad.x * bd.y - bd.x * ad.y);
      EXPECT_LE(det, 1e-9) << "point " << i << " inside a circumcircle";
    }
  }
}

}  // namespace
}  // namespace ossa::anim
