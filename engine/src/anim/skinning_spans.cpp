#include "ossa/anim/skinning_spans.hpp"

#include <algorithm>

namespace ossa::anim {

bool SkinningSpans::validate(std::size_t palette_size) const {
  const std::size_t n = positions.size();
  if (joints.size() != n || weights.size() != n || out_positions.size() != n) return false;
  if (!normals.empty() && normals.size() != n) return false;
  if (out_normals.size() != normals.size()) return false;
  if (n == 0) return true;
  // The largest joint index of the mesh (a branch-free, vectorizable loop).
  std::uint16_t top = 0;
  for (const u16vec4& j : joints) top = std::max(top, std::max(std::max(j.x, j.y), std::max(j.z, j.w)));
  return top < palette_size;
}

SkinningSpans SkinningSpans::forMesh(const MeshData& mesh) {
  SkinningSpans s;
  s.positions = mesh.positions;
  s.normals = mesh.normals;
  s.joints = mesh.joints;
  s.weights = mesh.weights;
  return s;
}

}  // namespace ossa::anim
