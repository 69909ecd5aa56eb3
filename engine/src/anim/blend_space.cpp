#include "ossa/anim/blend_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ossa::anim {
namespace {

constexpr float kInsideEps = 1e-6f;

/// Barycentric coordinates of x in (a, b, c); false when the triangle is degenerate.
bool barycentric(vec2 a, vec2 b, vec2 c, vec2 x, vec3& out) {
  const vec2 v0 = b - a, v1 = c - a, v2 = x - a;
  const float den = v0.x * v1.y - v1.x * v0.y;
  if (!(std::fabs(den) > 0.0f)) return false;
  const float wb = (v2.x * v1.y - v1.x * v2.y) / den;
  const float wc = (v0.x * v2.y - v2.x * v0.y) / den;
  out = vec3(1.0f - wb - wc, wb, wc);
  return true;
}

/// Parameter in [0, 1] of the point of segment (a, b) nearest x.
float nearestOnSegment(vec2 a, vec2 b, vec2 x) {
  const vec2 d = b - a;
  const float len2 = glm::dot(d, d);
  return len2 > 0.0f ? std::clamp(glm::dot(x - a, d) / len2, 0.0f, 1.0f) : 0.0f;
}

/// A triangle of the Bowyer-Watson working set with its circumcircle (in double).
struct WorkTriangle {
  std::uint32_t v[3];
  double cx, cy, r2;
};

WorkTriangle makeWork(std::uint32_t a, std::uint32_t b, std::uint32_t c, const std::vector<glm::dvec2>& p) {
  const glm::dvec2 A = p[a], B = p[b], C = p[c];
  const double d = 2.0 * (A.x * (B.y - C.y) + B.x * (C.y - A.y) + C.x * (A.y - B.y));
  WorkTriangle t{{a, b, c}, 0.0, 0.0, std::numeric_limits<double>::infinity()};
  if (d == 0.0) return t;  // collinear: contains everything, so it is replaced by the next point
  const double a2 = glm::dot(A, A), b2 = glm::dot(B, B), c2 = glm::dot(C, C);
  t.cx = (a2 * (B.y - C.y) + b2 * (C.y - A.y) + c2 * (A.y - B.y)) / d;
  t.cy = (a2 * (C.x - B.x) + b2 * (A.x - C.x) + c2 * (B.x - A.x)) / d;
  t.r2 = (A.x - t.cx) * (A.x - t.cx) + (A.y - t.cy) * (A.y - t.cy);
  return t;
}

/// Inserts point `i` (Bowyer-Watson step): removes the triangles whose circumcircle
/// holds it and fans the hole's boundary to it.
void insertPoint(std::uint32_t i, const std::vector<glm::dvec2>& p, std::vector<WorkTriangle>& tris) {
  std::vector<std::array<std::uint32_t, 2>> edges;
  std::vector<WorkTriangle> kept;
  for (const WorkTriangle& t : tris) {
    const double dx = p[i].x - t.cx, dy = p[i].y - t.cy;
    if (dx * dx + dy * dy <= t.r2) {
      for (int k = 0; k < 3; ++k) edges.push_back({t.v[k], t.v[(k + 1) % 3]});
    } else {
      kept.push_back(t);
    }
  }
  for (std::size_t a = 0; a < edges.size(); ++a) {
    bool shared = false;
    for (std::size_t b = 0; b < edges.size(); ++b)
      if (a != b && edges[a][0] == edges[b][1] && edges[a][1] == edges[b][0]) shared = true;
    if (!shared) kept.push_back(makeWork(edges[a][0], edges[a][1], i, p));
  }
  tris = std::move(kept);
}

}  // namespace

void blendWeights1D(std::span<const float> points, float x, std::span<float> weights) {
  std::fill(weights.begin(), weights.end(), 0.0f);
  const std::size_t n = points.size();
  if (n == 0 || weights.size() != n) return;
  if (!(x > points[0])) {
    weights[0] = 1.0f;
    return;
  }
  if (x >= points[n - 1]) {
    weights[n - 1] = 1.0f;
    return;
  }
  std::size_t i = 0;
  while (i + 2 < n && x >= points[i + 1]) ++i;
  const float t = (x - points[i]) / (points[i + 1] - points[i]);
  weights[i] = 1.0f - t;
  weights[i + 1] = t;
}

void blendWeights2D(std::span<const vec2> points, std::span<const BlendTriangle> triangles, vec2 scale, vec2 x,
                    std::span<float> weights) {
  std::fill(weights.begin(), weights.end(), 0.0f);
  if (points.empty() || weights.size() != points.size()) return;
  if (!std::isfinite(x.x) || !std::isfinite(x.y)) x = points[0];
  const vec2 xs = x * scale;
  float best = std::numeric_limits<float>::infinity();
  std::uint32_t bi = 0, bj = 0;
  float bt = 0.0f;
  for (const BlendTriangle& t : triangles) {
    const vec2 a = points[t[0]] * scale, b = points[t[1]] * scale, c = points[t[2]] * scale;
    vec3 w;
    if (!barycentric(a, b, c, xs, w)) continue;
    if (w.x >= -kInsideEps && w.y >= -kInsideEps && w.z >= -kInsideEps) {
      w = glm::max(w, vec3(0.0f));
      const float sum = w.x + w.y + w.z;
      weights[t[0]] = w.x / sum;
      weights[t[1]] = w.y / sum;
      weights[t[2]] = w.z / sum;
      return;
    }
    const vec2 corner[3] = {a, b, c};
    for (int k = 0; k < 3; ++k) {  // outside this triangle: its nearest edge point
      const float u = nearestOnSegment(corner[k], corner[(k + 1) % 3], xs);
      const vec2 q = glm::mix(corner[k], corner[(k + 1) % 3], u);
      const float d2 = glm::dot(q - xs, q - xs);
      if (d2 < best) best = d2, bi = t[k], bj = t[(k + 1) % 3], bt = u;
    }
  }
  if (!std::isfinite(best)) {  // no usable triangle: the first point
    weights[0] = 1.0f;
    return;
  }
  weights[bi] += 1.0f - bt;
  weights[bj] += bt;
}

vec2 axisScale(std::span<const vec2> points) {
  if (points.empty()) return vec2(1.0f);
  vec2 lo = points[0], hi = points[0];
  for (const vec2& p : points) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const vec2 extent = hi - lo;
  return vec2(extent.x > 0.0f ? 1.0f / extent.x : 1.0f, extent.y > 0.0f ? 1.0f / extent.y : 1.0f);
}

float signedArea2(vec2 a, vec2 b, vec2 c, vec2 scale) {
  const vec2 u = (b - a) * scale, v = (c - a) * scale;
  return u.x * v.y - u.y * v.x;
}

std::vector<BlendTriangle> triangulate(std::span<const vec2> points) {
  std::vector<BlendTriangle> out;
  const std::size_t n = points.size();
  if (n < 3) return out;
  const vec2 scale = axisScale(points);
  vec2 lo = points[0];
  for (const vec2& q : points) lo = glm::min(lo, q);
  std::vector<glm::dvec2> p;  // scaled into [0, 1]^2, then the super triangle's three corners
  for (const vec2& q : points) p.emplace_back(glm::dvec2((q - lo) * scale));
  const auto s = static_cast<std::uint32_t>(n);
  p.emplace_back(-100.0, -100.0);
  p.emplace_back(300.0, -100.0);
  p.emplace_back(-100.0, 300.0);
  std::vector<WorkTriangle> tris{makeWork(s, s + 1, s + 2, p)};
  for (std::uint32_t i = 0; i < s; ++i) insertPoint(i, p, tris);
  for (const WorkTriangle& t : tris) {
    if (t.v[0] >= s || t.v[1] >= s || t.v[2] >= s) continue;
    BlendTriangle b{t.v[0], t.v[1], t.v[2]};
    const float area = signedArea2(points[b[0]], points[b[1]], points[b[2]], scale);
    if (std::fabs(area) < 1e-6f) continue;  // a sliver along collinear points
    if (area < 0.0f) std::swap(b[1], b[2]);
    out.push_back(b);
  }
  return out;
}

}  // namespace ossa::anim
