#pragma once
// Tangent generation for normal-mapped meshes (part of the mesh-building layer,
// see mesh_builder.hpp): what glTF asks of a reader when a primitive with a normal
// map has no TANGENT, "MikkTSpace with the positions, normals and the normal
// texture's coordinates". Debian 12 packages no MikkTSpace library, so this is a
// small generator that follows its rules (docs/gltf.md, "Tangents").
#include "ossa/assets/model_asset.hpp"

namespace ossa {

/// Fills mesh.tangents (one per vertex) from its positions, normals and UV set
/// `uv_set` (0: MeshData::uvs, 1: MeshData::uvs1), the way MikkTSpace does:
///   - per triangle, the direction of increasing u (and, for the sign, of
///     increasing image height, which is decreasing v: UVs are v down), from its
///     positions and UVs;
///   - per corner, that direction projected into the plane of the vertex normal,
///     normalised and weighted by the corner's angle;
///   - per vertex, the sum over its corners of the same handedness (w), and of the
///     two handednesses the one with more weight (where MikkTSpace would split the
///     vertex, on a mirror seam that shares vertices; the vertex count is kept);
///   - xyz normalised and orthogonal to the normal; w = +1 or -1 so that
///     bitangent = w x cross(normal, xyz), as glTF's TANGENT.
/// Triangles with degenerate UVs or positions add nothing; a vertex that gets
/// nothing has any unit tangent orthogonal to its normal, w = +1 (never NaN).
/// Returns false, with tangents left as they were, when the mesh has no normals or
/// lacks the UV set.
bool generateTangents(MeshData& mesh, int uv_set);

}  // namespace ossa
