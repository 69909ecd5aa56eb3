// The distance of a mesh's vertices from a level of detail's surface (see lod_error.hpp).
#include "render/lod_error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ossa::lod {
namespace {

/// Barycentric weights of the point of triangle abc nearest to p (Ericson, Real-Time
/// Collision Detection, 5.1.5).
vec3 closestBary(vec3 p, vec3 a, vec3 b, vec3 c) {
  const vec3 ab = b - a, ac = c - a, ap = p - a;
  const float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0.0f && d2 <= 0.0f) return {1, 0, 0};
  const vec3 bp = p - b;
  const float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0.0f && d4 <= d3) return {0, 1, 0};
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0f && d1 >= 0.0f && d3 <= 0.0f) {
    const float v = d1 / (d1 - d3);
    return {1 - v, v, 0};
  }
  const vec3 cp = p - c;
  const float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0.0f && d5 <= d6) return {0, 0, 1};
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0f && d2 >= 0.0f && d6 <= 0.0f) {
    const float w = d2 / (d2 - d6);
    return {1 - w, 0, w};
  }
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0.0f && (d4 - d3) >= 0.0f && (d5 - d6) >= 0.0f) {
    const float w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - w, w};
  }
  const float denom = va + vb + vc;
  if (!(std::abs(denom) > 0.0f)) return {1, 0, 0};  // degenerate triangle: its first corner
  const float v = vb / denom, w = vc / denom;
  return {1 - v - w, v, w};
}

/// A uniform grid of the triangles' boxes, about one triangle per cell.
struct TriangleGrid {
  vec3 lo{0.0f};
  float cell = 1.0f;
  glm::ivec3 dims{1};
  std::vector<std::uint32_t> start;  ///< per cell + 1: into `tris`
  std::vector<std::uint32_t> tris;   ///< first indices of the triangles, by cell

  glm::ivec3 cellOf(vec3 p) const {
    return glm::clamp(glm::ivec3(glm::floor((p - lo) / cell)), glm::ivec3(0), dims - 1);
  }
  std::size_t id(glm::ivec3 c) const { return (std::size_t(c.z) * std::size_t(dims.y) + std::size_t(c.y)) * std::size_t(dims.x) + std::size_t(c.x); }

  TriangleGrid(std::span<const vec3> pos, std::span<const std::uint32_t> level) {
    vec3 hi(-std::numeric_limits<float>::max());
    lo = vec3(std::numeric_limits<float>::max());
    for (const vec3& p : pos) lo = glm::min(lo, p), hi = glm::max(hi, p);  // every vertex inside
    const vec3 size = glm::max(hi - lo, vec3(1e-6f));
    const float n = std::max(1.0f, float(level.size() / 3));
    cell = std::max({std::cbrt(size.x * size.y * size.z / n), 1e-3f * std::max({size.x, size.y, size.z})});
    dims = glm::clamp(glm::ivec3(glm::ceil(size / cell)), glm::ivec3(1), glm::ivec3(256));
    std::vector<std::vector<std::uint32_t>> cells(std::size_t(dims.x) * std::size_t(dims.y) * std::size_t(dims.z));
    for (std::uint32_t t = 0; t + 2 < level.size(); t += 3) {
      const vec3 a = pos[level[t]], b = pos[level[t + 1]], c = pos[level[t + 2]];
      const glm::ivec3 c0 = cellOf(glm::min(a, glm::min(b, c))), c1 = cellOf(glm::max(a, glm::max(b, c)));
      for (int z = c0.z; z <= c1.z; ++z)
        for (int y = c0.y; y <= c1.y; ++y)
          for (int x = c0.x; x <= c1.x; ++x) cells[id({x, y, z})].push_back(t);
    }
    start.push_back(0);
    for (const auto& c : cells) {
      tris.insert(tris.end(), c.begin(), c.end());
      start.push_back(static_cast<std::uint32_t>(tris.size()));
    }
  }
};

}  // namespace

namespace {

/// The distance from `p` to the nearest of the triangles `accept` lets through (max when none is).
float nearestIn(const TriangleGrid& grid, std::span<const vec3> pos, std::span<const std::uint32_t> level, vec3 p,
                const auto& accept) {
  const glm::ivec3 home = grid.cellOf(p);
  const int max_shell = std::max({grid.dims.x, grid.dims.y, grid.dims.z});
  float best = std::numeric_limits<float>::max();
  for (int r = 0; r <= max_shell; ++r) {  // shells of cells around the vertex's cell
    for (int z = std::max(home.z - r, 0); z <= std::min(home.z + r, grid.dims.z - 1); ++z)
      for (int y = std::max(home.y - r, 0); y <= std::min(home.y + r, grid.dims.y - 1); ++y)
        for (int x = std::max(home.x - r, 0); x <= std::min(home.x + r, grid.dims.x - 1); ++x) {
          if (std::max({std::abs(x - home.x), std::abs(y - home.y), std::abs(z - home.z)}) != r) continue;
          const std::size_t cell = grid.id({x, y, z});
          for (std::uint32_t k = grid.start[cell]; k < grid.start[cell + 1]; ++k) {
            const std::uint32_t t = grid.tris[k];
            if (!accept(t)) continue;
            const vec3 a = pos[level[t]], b = pos[level[t + 1]], c = pos[level[t + 2]];
            const vec3 w = closestBary(p, a, b, c);
            const float d = glm::length(p - (w.x * a + w.y * b + w.z * c));
            best = std::min(best, d);
          }
        }
    if (best <= float(r) * grid.cell) break;  // every point within r cells of the vertex's has been seen
  }
  return best;
}

}  // namespace

float surfaceDistance(std::span<const vec3> pos, std::span<const std::uint32_t> level, const VertexRegions& regions,
                      std::span<const std::uint32_t> tri_region, std::span<const std::uint32_t> vertices) {
  const TriangleGrid grid(pos, level);
  std::vector<bool> left;  // regions with a triangle in the level
  for (std::uint32_t r : tri_region) {
    if (r >= left.size()) left.resize(r + 1, false);
    left[r] = true;
  }
  float worst = 0.0f;
  for (const std::uint32_t v : vertices) {
    const std::span<const std::uint32_t> mine(regions.regions.data() + regions.first[v],
                                              regions.regions.data() + regions.first[v + 1]);
    const bool any_left = std::any_of(mine.begin(), mine.end(), [&](std::uint32_t r) { return r < left.size() && left[r]; });
    auto accept = [&](std::uint32_t t) {
      return !any_left || std::find(mine.begin(), mine.end(), tri_region[t / 3]) != mine.end();
    };
    worst = std::max(worst, nearestIn(grid, pos, level, pos[v], accept));
  }
  return worst;
}

}  // namespace ossa::lod
