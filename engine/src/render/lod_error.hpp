#pragma once
// How far a level of detail strays from the full mesh (mesh_lod.cpp): the largest distance
// of a vertex of the mesh from the level's surface, in the bind pose and in posed copies of
// the positions (the level's triangles posed with the same vertices). The nearest point is
// sought among the triangles of the vertex's own skin regions, so that two limbs that touch
// (at rest or in a pose) do not stand in for each other. Internal to the render module.
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "ossa/core/math.hpp"

namespace ossa::lod {

/// Per vertex, the skin regions of the full mesh's triangles that use it (CSR: vertex v's are
/// regions[first[v] .. first[v + 1])).
struct VertexRegions {
  std::vector<std::uint32_t> first, regions;

  /// Vertex v's regions.
  std::span<const std::uint32_t> of(std::uint32_t v) const {
    return std::span(regions).subspan(first[v], first[v + 1] - first[v]);
  }
};

/// The distance of the listed vertices of a mesh from the surface of one level (a triangle
/// list, `tri_region` per triangle), pose after pose: a vertex's nearest point is sought among
/// the triangles of its own regions, or of any region where none of its regions is left. What
/// does not depend on the pose is made once, and each vertex's nearest triangle in one pose
/// seeds its search in the next (the answer is exact either way; the seed only prunes).
/// `level` and `regions` must outlive it.
class LevelDistance {
 public:
  LevelDistance(std::span<const std::uint32_t> level, const VertexRegions& regions, std::span<const std::uint32_t> tri_region,
                std::span<const std::uint32_t> vertices);

  /// The largest distance of a listed vertex from the level's surface, with the mesh's
  /// vertices at `positions`.
  float operator()(std::span<const vec3> positions);

  /// Raises worst[v], for each listed vertex v, to its exact distance from the level's
  /// surface with the mesh's vertices at `positions` (`worst` is indexed by vertex number).
  /// Called pose after pose, it leaves each vertex's largest distance over the poses.
  void raiseDistances(std::span<const vec3> positions, std::span<float> worst);

 private:
  class Grids;
  std::span<const std::uint32_t> regionsOf(std::uint32_t v) const { return regions_->of(v); }

  std::span<const std::uint32_t> level_;
  const VertexRegions* regions_;
  std::vector<std::vector<std::uint32_t>> by_region_;  ///< first indices of the level's triangles, per region
  std::vector<std::uint32_t> all_;                     ///< first indices of all of them
  std::vector<std::uint32_t> todo_;                    ///< listed vertices not on the level (corners of their own regions' triangles are)
  /// A vertex's nearest triangle in the last pose (~0u: none) and the barycentric weights of
  /// the triangle's point nearest to it.
  struct Hint {
    std::uint32_t tri = ~0u;
    vec3 bary{1.0f, 0.0f, 0.0f};
  };
  std::vector<Hint> hint_;                             ///< per todo_ vertex
  std::vector<std::pair<float, std::uint32_t>> bound_; ///< scratch: (squared upper bound, index into todo_)
};

}  // namespace ossa::lod
