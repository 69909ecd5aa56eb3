#include "ossa/anim/morph_job.hpp"

#include <algorithm>

namespace ossa::anim {

bool MorphJob::validate() const {
  const std::size_t n = positions.size();
  if (out_positions.size() != n || (!normals.empty() && normals.size() != n) || out_normals.size() != normals.size())
    return false;
  for (const MorphTarget& t : targets) {
    if (t.channel < 0 || static_cast<std::size_t>(t.channel) >= weights.size()) return false;
    if (t.delta_positions.size() != t.vertices.size() || t.delta_normals.size() != t.vertices.size()) return false;
    if (!t.vertices.empty() && t.vertices.back() >= n) return false;  // strictly increasing (validate())
  }
  return true;
}

bool MorphJob::run() const {
  if (!validate()) return false;
  std::copy(positions.begin(), positions.end(), out_positions.begin());
  std::copy(normals.begin(), normals.end(), out_normals.begin());
  const bool with_normals = !normals.empty();
  for (const MorphTarget& t : targets) {
    const float w = weights[static_cast<std::size_t>(t.channel)];
    if (w == 0.0f) continue;  // only active targets cost time
    const std::size_t k = t.vertices.size();
    for (std::size_t i = 0; i < k; ++i) out_positions[t.vertices[i]] += w * t.delta_positions[i];
    if (with_normals)
      for (std::size_t i = 0; i < k; ++i) out_normals[t.vertices[i]] += w * t.delta_normals[i];
  }
  return true;
}

MorphJob MorphJob::forMesh(const MeshData& mesh) {
  MorphJob job;
  job.targets = mesh.morph_targets;
  job.positions = mesh.positions;
  job.normals = mesh.normals;
  return job;
}

}  // namespace ossa::anim
