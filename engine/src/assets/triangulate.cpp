// Ear clipping in the plane of the outer ring; holes are first joined to the
// outer ring by a bridge (two coincident edges), nearest visible corner first
// (Eberly, "Triangulation by Ear Clipping", 2002, simplified).
#include "ossa/assets/triangulate.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

namespace ossa {
namespace {

using glm::dvec2;

double cross(dvec2 a, dvec2 b, dvec2 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

void fan(std::uint32_t begin, std::size_t n, std::vector<std::uint32_t>& out) {
  for (std::uint32_t i = 1; i + 1 < n; ++i) out.insert(out.end(), {begin, begin + i, begin + i + 1});
}

/// True when segments ab and cd cross at a point inside both (touching or collinear: false).
bool properlyIntersect(dvec2 a, dvec2 b, dvec2 c, dvec2 d) {
  const double d1 = cross(a, b, c), d2 = cross(a, b, d), d3 = cross(c, d, a), d4 = cross(c, d, b);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

/// True when the direction from `a` to `b` lies inside the corner a0-a-a1 of a
/// counter-clockwise ring (O'Rourke's in-cone test).
bool inCone(dvec2 a0, dvec2 a, dvec2 a1, dvec2 b) {
  if (cross(a, a1, a0) >= 0) return cross(a, b, a0) > 0 && cross(b, a, a1) > 0;  // convex corner
  return !(cross(a, b, a1) >= 0 && cross(b, a, a0) >= 0);
}

double signedArea(const std::vector<dvec2>& p, const std::vector<std::uint32_t>& ring) {
  double a = 0.0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    dvec2 u = p[ring[i]], v = p[ring[(i + 1) % ring.size()]];
    a += u.x * v.y - v.x * u.y;
  }
  return 0.5 * a;
}

/// A quad, cut as ear clipping from corner 0 on would cut it (the usual
/// polygon: a polylist is mostly quads), without projecting or a ring: the 2D
/// cross product in the plane is the 3D one along the unit normal.
void quad(std::span<const vec3> pts, std::vector<std::uint32_t>& out) {
  const glm::dvec3 q[4] = {glm::dvec3(pts[0]), glm::dvec3(pts[1]), glm::dvec3(pts[2]), glm::dvec3(pts[3])};
  glm::dvec3 nrm(0.0);
  for (int i = 0; i < 4; ++i) {
    const glm::dvec3 a = q[i], b = q[(i + 1) % 4];
    nrm.x += (a.y - b.y) * (a.z + b.z);
    nrm.y += (a.z - b.z) * (a.x + b.x);
    nrm.z += (a.x - b.x) * (a.y + b.y);
  }
  const double len = glm::length(nrm);
  if (!(len > 0.0) || !std::isfinite(len)) return fan(0, 4, out);
  nrm /= len;
  auto cr = [&](int a, int b, int c) { return glm::dot(glm::cross(q[b] - q[a], q[c] - q[a]), nrm); };
  // Corner b of triangle (a, b, c) is an ear: convex, and the fourth corner s not inside.
  auto ear = [&](int a, int b, int c, int s) {
    const glm::dvec3 e = q[b] - q[a], inPlane = e - nrm * glm::dot(e, nrm);
    if (!(cr(a, b, c) > 1e-12 * (1.0 + glm::dot(inPlane, inPlane)))) return false;
    if (q[s] == q[a] || q[s] == q[b] || q[s] == q[c]) return true;
    return !(cr(a, b, s) >= 0 && cr(b, c, s) >= 0 && cr(c, a, s) >= 0);
  };
  if (ear(3, 0, 1, 2)) out.insert(out.end(), {3u, 0u, 1u, 1u, 2u, 3u});
  else if (ear(0, 1, 2, 3)) out.insert(out.end(), {0u, 1u, 2u, 0u, 2u, 3u});
  else if (ear(1, 2, 3, 0)) out.insert(out.end(), {1u, 2u, 3u, 0u, 1u, 3u});
  else if (ear(2, 3, 0, 1)) out.insert(out.end(), {2u, 3u, 0u, 0u, 1u, 2u});
  else out.insert(out.end(), {0u, 1u, 2u, 0u, 2u, 3u});  // no ear (self-intersecting): clipped anyway, as earClip does
}

}  // namespace

bool PolygonTriangulator::project(std::span<const vec3> pts, std::size_t outer) {
  // Newell normal of the outer ring: follows the winding, robust for concave polygons.
  glm::dvec3 nrm(0.0);
  for (std::size_t i = 0; i < outer; ++i) {
    glm::dvec3 a(pts[i]), b(pts[(i + 1) % outer]);
    nrm.x += (a.y - b.y) * (a.z + b.z);
    nrm.y += (a.z - b.z) * (a.x + b.x);
    nrm.z += (a.x - b.x) * (a.y + b.y);
  }
  const double len = glm::length(nrm);
  if (!(len > 0.0) || !std::isfinite(len)) return false;
  nrm /= len;
  glm::dvec3 u = std::abs(nrm.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  u = glm::normalize(u - nrm * glm::dot(u, nrm));
  const glm::dvec3 v = glm::cross(nrm, u);
  // In the (u, v) basis with u x v = normal, the outer ring winds counter-clockwise.
  p_.resize(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) p_[i] = {glm::dot(glm::dvec3(pts[i]), u), glm::dot(glm::dvec3(pts[i]), v)};
  ring_.resize(outer);
  std::iota(ring_.begin(), ring_.end(), 0u);
  return true;
}

void PolygonTriangulator::earClip(std::vector<std::uint32_t>& out) {
  std::size_t guard = 0, i = 0;
  while (ring_.size() > 3) {
    const std::size_t m = ring_.size();
    const std::uint32_t ia = ring_[(i + m - 1) % m], ib = ring_[i % m], ic = ring_[(i + 1) % m];
    const dvec2 a = p_[ia], b = p_[ib], c = p_[ic];
    bool ear = cross(a, b, c) > 1e-12 * (1.0 + glm::dot(b - a, b - a));
    if (ear) {
      for (std::size_t k = 0; k < m && ear; ++k) {
        const std::uint32_t q = ring_[k];
        if (q == ia || q == ib || q == ic) continue;
        const dvec2 s = p_[q];
        if (s == a || s == b || s == c) continue;  // also a bridge's second copy of a corner
        if (cross(a, b, s) >= 0 && cross(b, c, s) >= 0 && cross(c, a, s) >= 0) ear = false;
      }
    }
    if (ear || guard > m) {  // after a full fruitless lap, clip anyway (self-intersecting input)
      out.insert(out.end(), {ia, ib, ic});
      ring_.erase(ring_.begin() + static_cast<std::ptrdiff_t>(i % m));
      guard = 0;
      if (i >= ring_.size()) i = 0;
    } else {
      ++guard;
      i = (i + 1) % m;
    }
  }
  out.insert(out.end(), {ring_[0], ring_[1], ring_[2]});
}

void PolygonTriangulator::polygon(std::span<const vec3> points, std::vector<std::uint32_t>& out) {
  const std::size_t n = points.size();
  if (n < 3) return;
  if (n == 3) {
    out.insert(out.end(), {0u, 1u, 2u});
    return;
  }
  if (n == 4) return quad(points, out);
  // Degenerate, or too large for ear clipping on hostile input: a fan is as good as anything.
  if (n > kMaxEarClipCorners || !project(points, n)) return fan(0, n, out);
  earClip(out);
}

bool PolygonTriangulator::bridgeHole(std::size_t begin, std::size_t size) {
  hole_.resize(size);
  std::iota(hole_.begin(), hole_.end(), static_cast<std::uint32_t>(begin));
  if (signedArea(p_, hole_) > 0) std::reverse(hole_.begin(), hole_.end());  // holes wind clockwise
  std::size_t mi = 0;
  for (std::size_t i = 1; i < size; ++i)
    if (p_[hole_[i]].x > p_[hole_[mi]].x) mi = i;
  const dvec2 mp = p_[hole_[mi]];
  std::vector<std::pair<double, std::size_t>> order(ring_.size());
  for (std::size_t k = 0; k < ring_.size(); ++k) order[k] = {glm::dot(p_[ring_[k]] - mp, p_[ring_[k]] - mp), k};
  std::sort(order.begin(), order.end());
  // The bridge must not cross any ring edge nor any hole edge (holes not yet joined included).
  auto crossesAny = [&](dvec2 vp) {
    auto blocked = [&](dvec2 c, dvec2 d) {
      if (c == vp || d == vp || c == mp || d == mp) return false;
      return properlyIntersect(vp, mp, c, d);
    };
    for (std::size_t e = 0; e < ring_.size(); ++e)
      if (blocked(p_[ring_[e]], p_[ring_[(e + 1) % ring_.size()]])) return true;
    for (const auto& [first, count] : holes_)
      for (std::uint32_t e = 0; e < count; ++e)
        if (blocked(p_[first + e], p_[first + (e + 1) % count])) return true;
    return false;
  };
  for (const auto& [dist, k] : order) {
    const std::size_t m = ring_.size();
    const dvec2 vp = p_[ring_[k]];
    if (vp == mp) continue;
    if (!inCone(p_[ring_[(k + m - 1) % m]], vp, p_[ring_[(k + 1) % m]], mp)) continue;
    if (crossesAny(vp)) continue;
    // Splice: ... V, M, hole after M ..., M, V, ...
    std::vector<std::uint32_t> insert;
    insert.reserve(size + 2);
    for (std::size_t i = 0; i <= size; ++i) insert.push_back(hole_[(mi + i) % size]);
    insert.push_back(ring_[k]);
    ring_.insert(ring_.begin() + static_cast<std::ptrdiff_t>(k + 1), insert.begin(), insert.end());
    return true;
  }
  return false;
}

bool PolygonTriangulator::polygonWithHoles(std::span<const vec3> points, std::span<const std::uint32_t> ring_sizes,
                                           std::vector<std::uint32_t>& out) {
  const std::size_t outer = ring_sizes.empty() ? points.size() : std::min<std::size_t>(ring_sizes[0], points.size());
  if (ring_sizes.size() <= 1) {
    polygon(points.first(outer), out);
    return true;
  }
  std::size_t total = 0;
  bool sane = true;
  for (std::uint32_t s : ring_sizes) {
    total += s;
    sane = sane && s >= 3;
  }
  sane = sane && total == points.size() && total <= kMaxEarClipCorners;
  if (!sane || !project(points, outer)) {
    polygon(points.first(outer), out);
    return false;
  }
  holes_.clear();
  std::size_t at = outer;
  for (std::size_t h = 1; h < ring_sizes.size(); ++h) {
    holes_.push_back({static_cast<std::uint32_t>(at), ring_sizes[h]});
    at += ring_sizes[h];
  }
  // Rightmost hole first, so a later hole's bridge may end on an earlier hole's corners.
  std::vector<std::size_t> byX(holes_.size());
  std::iota(byX.begin(), byX.end(), 0u);
  auto maxX = [&](std::size_t h) {
    double x = -INFINITY;
    for (std::uint32_t i = holes_[h].first; i < holes_[h].first + holes_[h].second; ++i) x = std::max(x, p_[i].x);
    return x;
  };
  std::sort(byX.begin(), byX.end(), [&](std::size_t a, std::size_t b) { return maxX(a) > maxX(b); });
  for (std::size_t h : byX) {
    if (!bridgeHole(holes_[h].first, holes_[h].second)) {
      polygon(points.first(outer), out);
      return false;
    }
  }
  earClip(out);
  return true;
}

void triangulatePolygon(std::span<const vec3> points, std::vector<std::uint32_t>& out) {
  PolygonTriangulator t;
  t.polygon(points, out);
}

}  // namespace ossa
