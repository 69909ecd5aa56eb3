#pragma once
// The offline mesh-building layer every importer uses (ozz's style: raw data
// in, validated runtime data out; docs/architecture.md "Mesh building").
// A format parses its files into attribute arrays and index tuples; this layer
// turns them into MeshData:
//   MeshBuilder         corners (position, normal, uv, colour, influence
//                       indices) -> deduplicated vertices, one mesh per part
//                       (material group); polygons (with holes), strips and
//                       fans -> triangles; smooth normals where a file has none.
//   skin_influences.hpp any number of (joint, weight) pairs per vertex -> the
//                       4 packed influences; rigid binding of a static mesh.
//   triangulate.hpp     ear clipping of polygons with holes.
//   MeshBudget          vertex and triangle totals against ImportLimits.
// Typical use (the COLLADA importer does this per <geometry>):
//   MeshBuilder b(sources);                 // strided float views, transforms
//   auto part = b.part("material-symbol");
//   for each polygon: v[i] = b.addCorner(part, {pos, nrm, uv}) (kNoIndex: an
//                     index is out of range, b.badAttribute() says which);
//                     b.addPolygon(part, v);
//   auto meshes = b.finish("name");         // normals generated where missing
//   OSSA_TRY(budget.add(vertices, triangles));
//   bindRigid(mesh, node) or applySkin(mesh, packSkin(raw), fallback_joint);
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ossa/assets/importer.hpp"
#include "ossa/assets/model_asset.hpp"
#include "ossa/assets/skin_influences.hpp"
#include "ossa/assets/triangulate.hpp"
#include "ossa/core/math.hpp"
#include "ossa/core/result.hpp"

namespace ossa {

/// "No index": an absent attribute in a Corner, a failed addCorner().
inline constexpr std::uint32_t kNoIndex = 0xffffffffu;

/// A read-only strided view of float attribute data (a COLLADA accessor, a
/// decoded glTF accessor): component k of element i is data[i * stride + k].
/// The caller guarantees count elements of `width` readable components.
struct FloatView {
  const float* data = nullptr;
  std::size_t count = 0;   ///< elements; 0: the attribute is absent
  std::size_t stride = 0;  ///< floats from one element to the next (>= width)
  std::size_t width = 0;   ///< components per element: 3 positions/normals, 2 uvs, 3 or 4 colours
  float at(std::size_t i, std::size_t k) const { return data[i * stride + k]; }
};

/// The attribute arrays corners index, and how they map to engine space.
struct MeshSources {
  FloatView positions;               ///< width 3; required (count is MeshData::source_positions)
  FloatView normals;                 ///< width 3, or absent
  FloatView uvs;                     ///< width >= 2, or absent
  FloatView colors;                  ///< width 3 (alpha 1) or 4, linear RGBA, or absent
  mat4 position_transform{1.0f};     ///< file -> engine space for positions (default identity)
  mat3 normal_transform{1.0f};       ///< for normals, which are then renormalised (default identity)
  bool flip_v = false;               ///< uv (u, 1 - v): for files with v up (COLLADA); glTF is already v down
};

/// One polygon corner: indices into the MeshSources arrays.
struct Corner {
  std::uint32_t position = 0;         ///< into positions; also the vertex's source_index
  std::uint32_t normal = kNoIndex;    ///< into normals; kNoIndex: none (the part gets smooth normals)
  std::uint32_t uv = kNoIndex;        ///< into uvs; kNoIndex: none ((0, 0) when other corners have uvs)
  std::uint32_t color = kNoIndex;     ///< into colors; kNoIndex: none (white when other corners have colours)
  std::uint32_t influence = kNoIndex; ///< into the caller's PackedSkin; kNoIndex: the position index
};

/// Which index of a corner is out of range (CornerAttribute::none: none is).
enum class CornerAttribute : std::uint8_t { none, position, normal, uv, color };

/// One built mesh and the part key it was built for.
struct BuiltMesh {
  MeshData mesh;  ///< positions, normals, uvs, colors, indices, source_index; no skin (bindRigid/applySkin)
  std::string key;  ///< the part's key (COLLADA: the material symbol)
  /// Per vertex: Corner::influence, or the position index where a corner gave none; empty when no
  /// corner gave one (then use mesh.source_index: applySkin(mesh, packed, fallback)).
  std::vector<std::uint32_t> influence_index;
};

/// Builds the meshes of one geometry; see the header comment. Holds views of
/// the sources: they must outlive the builder. Not thread-safe; one per geometry.
class MeshBuilder {
 public:
  explicit MeshBuilder(const MeshSources& sources);
  /// The part (material group) with this key, created empty on first use.
  std::uint32_t part(std::string_view key);
  /// Switches the normal, uv and colour arrays later corners index (a format
  /// whose primitives each name their own, as COLLADA's may); positions and
  /// transforms stay. Corners with equal indices into different arrays are
  /// different vertices. The views must outlive the builder.
  void useAttributes(const FloatView& normals, const FloatView& uvs, const FloatView& colors);
  /// Room for about `corners` more corners in `part` (at most the largest
  /// source's count of new vertices) and `triangles` more triangles.
  void reserve(std::uint32_t part, std::size_t corners, std::size_t triangles = 0);
  /// The part-local vertex of this corner: an earlier one with the same
  /// indices, or a new one. kNoIndex when an index is out of range.
  std::uint32_t addCorner(std::uint32_t part, const Corner& c);
  /// The first out-of-range index of `c` (for the caller's error message).
  CornerAttribute badAttribute(const Corner& c) const;
  /// The size of the source `a` indexes (for messages).
  std::size_t sourceCount(CornerAttribute a) const;
  /// One triangle of part-local vertices (from addCorner), as given.
  void addTriangle(std::uint32_t part, std::uint32_t a, std::uint32_t b, std::uint32_t c);
  /// A polygon of part-local vertices, in order: triangulated (PolygonTriangulator::polygon).
  void addPolygon(std::uint32_t part, std::span<const std::uint32_t> vertices);
  /// A polygon with holes: the outer ring's vertices, then each hole's;
  /// ring_sizes as PolygonTriangulator::polygonWithHoles. False: holes not cut.
  bool addPolygonWithHoles(std::uint32_t part, std::span<const std::uint32_t> vertices, std::span<const std::uint32_t> ring_sizes);
  /// A triangle strip (alternate triangles flipped to keep the winding) or a
  /// fan around vertices[0]; triangles with a repeated vertex are skipped.
  void addStrip(std::uint32_t part, std::span<const std::uint32_t> vertices);
  void addFan(std::uint32_t part, std::span<const std::uint32_t> vertices);
  /// Triangles of `part` so far.
  std::size_t triangleCount(std::uint32_t part) const;

  /// The parts that have triangles, in the order they were created. Each is
  /// named `name`, or "name/key" when the builder had several parts and the key
  /// is not empty. A part where some corner had no normal gets smooth normals
  /// for all its vertices (smoothNormals); uvs / colors stay empty when no
  /// corner of the part had one. The builder is empty afterwards.
  std::vector<BuiltMesh> finish(std::string_view name);

 private:
  struct Part {
    BuiltMesh built;
    bool has_normals = true, has_uvs = false, has_colors = false;
  };
  struct Node {
    std::uint32_t normal, uv, color, influence, part, set, vertex, next;
  };
  std::uint32_t emit(std::uint32_t part, const Corner& c);

  MeshSources src_;
  std::uint32_t set_ = 0;            ///< which useAttributes() call the current arrays came from
  std::vector<Part> parts_;
  std::vector<std::uint32_t> head_;  ///< per position: first Node of its chain
  std::vector<Node> nodes_;          ///< the dedupe chains (no hashing, no allocation per vertex)
  std::vector<vec3> scratch_points_;
  std::vector<std::uint32_t> scratch_tris_;
  PolygonTriangulator triangulator_;
};

/// Angle-weighted smooth normals, shared by vertices with the same source_index
/// (one normal per file position, also across UV seams); replaces m.normals.
/// For flat normals give every corner its own source index. A vertex of no
/// non-degenerate triangle gets +Y.
void smoothNormals(MeshData& m);

/// What an import instantiates so far, against ImportLimits and a hard cap (instancing can multiply geometry).
class MeshBudget {
 public:
  /// Vertices plus triangles of all meshes of one import, whatever the limits say.
  static constexpr std::uint64_t kMaxVerticesAndTriangles = 64'000'000;
  explicit MeshBudget(const ImportLimits& limits) : limits_(limits) {}
  /// Adds counts; the error (without a file: the caller adds it) is Errc::invalid_data past
  /// kMaxVerticesAndTriangles, else Errc::limit as limitError("vertices (so far)", ...)
  /// past max_vertices / max_triangles. The totals include the counts added.
  Status add(std::uint64_t vertices, std::uint64_t triangles);
  std::uint64_t vertices() const { return vertices_; }
  std::uint64_t triangles() const { return triangles_; }

 private:
  ImportLimits limits_;
  std::uint64_t vertices_ = 0, triangles_ = 0;
};

inline std::uint32_t MeshBuilder::addCorner(std::uint32_t part, const Corner& c) {
  if (c.position >= src_.positions.count) return kNoIndex;
  for (std::uint32_t i = head_[c.position]; i != kNoIndex; i = nodes_[i].next) {
    const Node& e = nodes_[i];
    if (e.normal == c.normal && e.uv == c.uv && e.part == part && e.color == c.color && e.influence == c.influence &&
        e.set == set_)
      return e.vertex;
  }
  return emit(part, c);
}

}  // namespace ossa
