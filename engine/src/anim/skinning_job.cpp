#include "ossa/anim/skinning_job.hpp"

#include "ossa/assets/model_asset.hpp"

namespace ossa::anim {

bool SkinningJob::validate() const {
  const std::size_t n = positions.size();
  if (joints.size() != n || weights.size() != n || out_positions.size() != n) return false;
  if (!normals.empty() && normals.size() != n) return false;
  if (out_normals.size() != normals.size()) return false;
  for (const u16vec4& j : joints)
    for (int k = 0; k < kMaxInfluences; ++k)
      if (j[k] >= palette.size()) return false;
  return true;
}

bool SkinningJob::run() const {
  if (!validate()) return false;
  for (std::size_t v = 0; v < positions.size(); ++v) {
    const u16vec4 j = joints[v];
    const vec4 w = weights[v];
    const vec4 p(positions[v], 1.0f);
    vec4 sp(0.0f);
    for (int k = 0; k < kMaxInfluences; ++k) sp += w[k] * (palette[j[k]] * p);
    out_positions[v] = vec3(sp);
    if (!normals.empty()) {
      const vec4 n(normals[v], 0.0f);
      vec4 sn(0.0f);
      for (int k = 0; k < kMaxInfluences; ++k) sn += w[k] * (palette[j[k]] * n);
      out_normals[v] = glm::normalize(vec3(sn));
    }
  }
  return true;
}

}  // namespace ossa::anim
