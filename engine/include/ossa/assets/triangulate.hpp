#pragma once
// Triangulation of planar polygons, with or without holes, for importers (part
// of the mesh-building layer, see mesh_builder.hpp). Works on 3D points: the
// plane is the outer ring's Newell normal, so the triangles keep the ring's
// winding (counter-clockwise around that normal).
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "ossa/core/math.hpp"

namespace ossa {

/// Above this many corners (all rings together) a polygon is not ear clipped:
/// an outer ring is fanned and holes are not cut (ear clipping is quadratic).
inline constexpr std::size_t kMaxEarClipCorners = 1000;

/// Triangulates polygons; keeps its scratch memory between calls, so one
/// instance per import allocates only while its buffers grow. Not thread-safe.
class PolygonTriangulator {
 public:
  /// Ear clipping of one polygon given by its corners in order; appends
  /// triangles of local corner indices (0..points.size()-1) to `out`. Concave
  /// polygons are cut correctly; a degenerate (zero-area) polygon, or one of
  /// more than kMaxEarClipCorners corners, is fanned from corner 0. Self-
  /// intersecting input gives some triangulation, never a hang.
  void polygon(std::span<const vec3> points, std::vector<std::uint32_t>& out);

  /// A polygon with holes: `points` holds the outer ring, then each hole ring;
  /// ring_sizes[0] is the outer ring's corner count, ring_sizes[1..] the holes'.
  /// Holes may wind either way; each is bridged into the outer ring and the
  /// result ear clipped, so no triangle covers a hole. Appends triangles of
  /// indices into `points`. Returns false when the holes could not be cut (too
  /// many corners, a degenerate outer ring, a hole with no visible bridge, a
  /// ring of fewer than 3 corners): then only the outer ring is triangulated.
  bool polygonWithHoles(std::span<const vec3> points, std::span<const std::uint32_t> ring_sizes,
                        std::vector<std::uint32_t>& out);

 private:
  bool project(std::span<const vec3> points, std::size_t outer);
  void earClip(std::vector<std::uint32_t>& out);
  bool bridgeHole(std::size_t begin, std::size_t size);

  std::vector<glm::dvec2> p_;        ///< corners in the plane
  std::vector<std::uint32_t> ring_;  ///< the ring being clipped (indices into p_)
  std::vector<std::uint32_t> hole_;  ///< scratch for one hole's ring
  std::vector<std::pair<std::uint32_t, std::uint32_t>> holes_;  ///< (first corner, corners) of each hole
};

/// PolygonTriangulator::polygon with a temporary triangulator.
void triangulatePolygon(std::span<const vec3> points, std::vector<std::uint32_t>& out);

}  // namespace ossa
