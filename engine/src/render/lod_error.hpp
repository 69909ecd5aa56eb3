#pragma once
// How far a level of detail strays from the full mesh (mesh_lod.cpp): the largest distance
// of a vertex of the mesh from the level's surface, in the bind pose and in posed copies of
// the positions (the level's triangles posed with the same vertices). The nearest point is
// sought among the triangles of the vertex's own skin regions, so that two limbs that touch
// (at rest or in a pose) do not stand in for each other. Internal to the render module.
#include <cstdint>
#include <span>
#include <vector>

#include "ossa/core/math.hpp"

namespace ossa::lod {

/// Per vertex, the skin regions of the full mesh's triangles that use it (CSR: vertex v's are
/// regions[first[v] .. first[v + 1])).
struct VertexRegions {
  std::vector<std::uint32_t> first, regions;
};

/// The largest distance of a vertex listed in `vertices` from the surface of `level` (a
/// triangle list over `positions`, not empty; `tri_region` per triangle): its nearest point
/// among the triangles of its regions, or of any region where none of its regions is left.
float surfaceDistance(std::span<const vec3> positions, std::span<const std::uint32_t> level, const VertexRegions& regions,
                      std::span<const std::uint32_t> tri_region, std::span<const std::uint32_t> vertices);

}  // namespace ossa::lod
