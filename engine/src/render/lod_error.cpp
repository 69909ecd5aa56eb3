// The distance of a mesh's vertices from a level of detail's surface (see lod_error.hpp).
#include "render/lod_error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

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

/// A uniform grid of some of a level's triangles (by their boxes), about one triangle per cell.
struct TriangleGrid {
  vec3 lo{0.0f};
  float cell = 1.0f;
  glm::ivec3 dims{1};
  std::vector<std::uint32_t> start;  ///< per cell + 1: into `tris`
  std::vector<std::uint32_t> tris;   ///< first indices of the triangles, by cell

  glm::ivec3 cellOf(vec3 p) const {
    return glm::clamp(glm::ivec3(glm::floor((p - lo) / cell)), glm::ivec3(0), dims - 1);
  }
  std::size_t id(glm::ivec3 c) const {
    return (std::size_t(c.z) * std::size_t(dims.y) + std::size_t(c.y)) * std::size_t(dims.x) + std::size_t(c.x);
  }

  /// `firsts`: the first indices into `level` of the triangles to hold.
  TriangleGrid(std::span<const vec3> pos, std::span<const std::uint32_t> level, std::span<const std::uint32_t> firsts) {
    vec3 hi(-std::numeric_limits<float>::max());
    lo = vec3(std::numeric_limits<float>::max());
    for (std::uint32_t t : firsts)
      for (int k = 0; k < 3; ++k) lo = glm::min(lo, pos[level[t + k]]), hi = glm::max(hi, pos[level[t + k]]);
    const vec3 size = glm::max(hi - lo, vec3(1e-6f));
    const float n = std::max(1.0f, float(firsts.size()));
    cell = std::max({std::cbrt(size.x * size.y * size.z / n), 1e-3f * std::max({size.x, size.y, size.z})});
    dims = glm::clamp(glm::ivec3(glm::ceil(size / cell)), glm::ivec3(1), glm::ivec3(256));
    std::vector<std::uint32_t> count(std::size_t(dims.x) * std::size_t(dims.y) * std::size_t(dims.z) + 1, 0);
    forEachCell(pos, level, firsts, [&](std::size_t c, std::uint32_t) { ++count[c + 1]; });
    for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
    start = count;
    tris.resize(count.back());
    forEachCell(pos, level, firsts, [&](std::size_t c, std::uint32_t t) { tris[count[c]++] = t; });
  }

  /// Calls f(cell, t) for each cell that triangle t's box overlaps.
  void forEachCell(std::span<const vec3> pos, std::span<const std::uint32_t> level, std::span<const std::uint32_t> firsts,
                   const auto& f) const {
    for (std::uint32_t t : firsts) {
      const vec3 a = pos[level[t]], b = pos[level[t + 1]], c = pos[level[t + 2]];
      const glm::ivec3 c0 = cellOf(glm::min(a, glm::min(b, c))), c1 = cellOf(glm::max(a, glm::max(b, c)));
      for (int z = c0.z; z <= c1.z; ++z)
        for (int y = c0.y; y <= c1.y; ++y)
          for (int x = c0.x; x <= c1.x; ++x) f(id({x, y, z}), t);
    }
  }

  /// A lower bound on the distance from `p` to any cell outside the box of cells within
  /// `r` of `home` (max when that box covers the grid).
  float beyond(vec3 p, glm::ivec3 home, int r) const {
    float d = std::numeric_limits<float>::max();
    for (int k = 0; k < 3; ++k) {
      if (home[k] - r > 0) d = std::min(d, p[k] - (lo[k] + float(home[k] - r) * cell));
      if (home[k] + r < dims[k] - 1) d = std::min(d, lo[k] + float(home[k] + r + 1) * cell - p[k]);
    }
    return d;
  }
};

/// The squared distance from `p` to the point of triangle `t` (a first index into `level`)
/// with barycentric weights `w`.
float distance2At(std::span<const vec3> pos, std::span<const std::uint32_t> level, std::uint32_t t, vec3 w, vec3 p) {
  const vec3 d = p - (w.x * pos[level[t]] + w.y * pos[level[t + 1]] + w.z * pos[level[t + 2]]);
  return glm::dot(d, d);
}

/// The nearest triangle found so far: squared distance, first index and the barycentric
/// weights of its point nearest to the vertex.
struct Nearest {
  float d2 = std::numeric_limits<float>::max();
  std::uint32_t tri = ~0u;
  vec3 bary{1.0f, 0.0f, 0.0f};
};

/// Lowers `best` to the nearest triangle of `grid` to `p`, where one is nearer. With
/// `home_only`, only the triangles of p's own cell are tried (a cheap upper bound).
void nearestIn(const TriangleGrid& grid, std::span<const vec3> pos, std::span<const std::uint32_t> level, vec3 p, Nearest& best,
               bool home_only = false) {
  const glm::ivec3 home = grid.cellOf(p);
  const int max_shell = home_only ? 0 : std::max({grid.dims.x, grid.dims.y, grid.dims.z});
  for (int r = 0; r <= max_shell; ++r) {  // shells of cells around the vertex's (clamped) cell
    for (int z = std::max(home.z - r, 0); z <= std::min(home.z + r, grid.dims.z - 1); ++z)
      for (int y = std::max(home.y - r, 0); y <= std::min(home.y + r, grid.dims.y - 1); ++y)
        for (int x = std::max(home.x - r, 0); x <= std::min(home.x + r, grid.dims.x - 1); ++x) {
          if (std::max({std::abs(x - home.x), std::abs(y - home.y), std::abs(z - home.z)}) != r) continue;
          const std::size_t cell = grid.id({x, y, z});
          for (std::uint32_t k = grid.start[cell]; k < grid.start[cell + 1]; ++k) {
            const std::uint32_t t = grid.tris[k];
            const vec3 a = pos[level[t]], b = pos[level[t + 1]], c = pos[level[t + 2]];
            const vec3 out = glm::max(glm::max(glm::min(a, glm::min(b, c)) - p, p - glm::max(a, glm::max(b, c))), vec3(0.0f));
            if (glm::dot(out, out) >= best.d2) continue;  // its box is already farther
            const vec3 w = closestBary(p, a, b, c);
            const float d2 = distance2At(pos, level, t, w, p);
            if (d2 < best.d2) best = {d2, t, w};
          }
        }
    const float bound = std::max(grid.beyond(p, home, r), 0.0f);
    if (best.d2 <= bound * bound) break;  // no unseen triangle can be nearer
  }
}

}  // namespace

LevelDistance::LevelDistance(std::span<const std::uint32_t> level, const VertexRegions& regions,
                             std::span<const std::uint32_t> tri_region, std::span<const std::uint32_t> vertices)
    : level_(level), regions_(&regions) {
  for (std::uint32_t t = 0; t < tri_region.size(); ++t) {
    if (tri_region[t] >= by_region_.size()) by_region_.resize(tri_region[t] + 1);
    by_region_[tri_region[t]].push_back(3 * t);
    all_.push_back(3 * t);
  }
  // A corner of a level triangle of one of its own regions is on the surface: distance 0.
  std::vector<bool> on_surface(regions.first.size(), false);
  for (std::uint32_t t = 0; t < tri_region.size(); ++t)
    for (std::uint32_t c = 0; c < 3; ++c) {
      const std::uint32_t v = level[3 * t + c];
      const auto mine = regionsOf(v);
      if (std::find(mine.begin(), mine.end(), tri_region[t]) != mine.end()) on_surface[v] = true;
    }
  for (std::uint32_t v : vertices)
    if (!on_surface[v]) todo_.push_back(v);
  hint_.assign(todo_.size(), Hint{});
}

/// The level's triangle grids in one pose: one per region with triangles in the level, and
/// one of all of them (for a vertex none of whose regions is left), each made on first use.
class LevelDistance::Grids {
 public:
  Grids(const LevelDistance& d, std::span<const vec3> pos) : d_(d), pos_(pos), region_grids_(d.by_region_.size()) {}

  /// Lowers `best` to the nearest triangle to vertex v among its own regions' (see nearestIn).
  void search(std::uint32_t v, Nearest& best, bool home_only) {
    bool found = false;
    for (const std::uint32_t r : d_.regionsOf(v)) {
      if (r >= d_.by_region_.size() || d_.by_region_[r].empty()) continue;
      if (!region_grids_[r]) region_grids_[r].emplace(pos_, d_.level_, d_.by_region_[r]);
      nearestIn(*region_grids_[r], pos_, d_.level_, pos_[v], best, home_only);
      found = true;
    }
    if (found) return;
    if (!all_grid_) all_grid_.emplace(pos_, d_.level_, d_.all_);
    nearestIn(*all_grid_, pos_, d_.level_, pos_[v], best, home_only);
  }

 private:
  const LevelDistance& d_;
  std::span<const vec3> pos_;
  std::vector<std::optional<TriangleGrid>> region_grids_;
  std::optional<TriangleGrid> all_grid_;
};

float LevelDistance::operator()(std::span<const vec3> pos) {
  // Only the largest distance is wanted, so each vertex starts with an upper bound: the
  // point of its nearest triangle in the last pose, at the same barycentric weights, is a
  // point of that triangle in this pose too; in the first pose, the nearest triangle of the
  // vertex's own grid cell (none there: no bound). Vertices are searched from the largest
  // bound down (a heap: usually only a few are), and once a bound is no more than the worst
  // distance found, no vertex left can raise it.
  Grids grids(*this, pos);
  std::vector<std::pair<float, std::uint32_t>>& bound = bound_;  // (squared bound, index into todo_)
  bound.resize(todo_.size());
  for (std::size_t i = 0; i < todo_.size(); ++i) {
    Hint& h = hint_[i];
    if (h.tri == ~0u) {
      Nearest seed;
      grids.search(todo_[i], seed, true);
      h = {seed.tri, seed.bary};
    }
    bound[i] = {h.tri == ~0u ? std::numeric_limits<float>::max() : distance2At(pos, level_, h.tri, h.bary, pos[todo_[i]]),
                static_cast<std::uint32_t>(i)};
  }
  std::make_heap(bound.begin(), bound.end());
  float worst2 = 0.0f;
  for (auto end = bound.end(); end != bound.begin(); --end) {
    std::pop_heap(bound.begin(), end);
    const auto [ub, i] = *(end - 1);
    if (ub <= worst2) break;
    Nearest best{ub, hint_[i].tri, hint_[i].bary};
    grids.search(todo_[i], best, false);
    hint_[i] = {best.tri, best.bary};
    worst2 = std::max(worst2, best.d2);
  }
  return std::sqrt(worst2);
}

void LevelDistance::raiseDistances(std::span<const vec3> pos, std::span<float> worst) {
  Grids grids(*this, pos);
  for (std::size_t i = 0; i < todo_.size(); ++i) {
    Hint& h = hint_[i];
    const std::uint32_t v = todo_[i];
    Nearest best;
    if (h.tri != ~0u) best = {distance2At(pos, level_, h.tri, h.bary, pos[v]), h.tri, h.bary};
    grids.search(v, best, false);
    h = {best.tri, best.bary};
    if (best.tri != ~0u) worst[v] = std::max(worst[v], std::sqrt(best.d2));
  }
}

}  // namespace ossa::lod
