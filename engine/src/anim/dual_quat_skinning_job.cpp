#include "ossa/anim/dual_quat_skinning_job.hpp"

#include <algorithm>
#include <cmath>

namespace ossa::anim {
namespace {

/// The weights the shader uses: renormalized, (1, 0, 0, 0) when they sum to zero.
vec4 normalizedWeights(const vec4& w) {
  const float total = w.x + w.y + w.z + w.w;
  return total > 0.0f ? w / total : vec4(1.0f, 0.0f, 0.0f, 0.0f);
}

/// The blended unit dual quaternion of one vertex (header comment).
DualQuat blend(const DualQuat* palette, const u16vec4& j, const vec4& w) {
  const DualQuat& q0 = palette[j.x];
  vec4 real = q0.real * w.x, dual = q0.dual * w.x;
  for (int k = 1; k < 4; ++k) {
    const DualQuat& q = palette[j[k]];
    const float s = glm::dot(q.real, q0.real) < 0.0f ? -w[k] : w[k];
    real += q.real * s;
    dual += q.dual * s;
  }
  const float len = std::sqrt(glm::dot(real, real));
  if (!(len > 1e-20f)) return DualQuat{};
  return {real / len, dual / len};
}

template <bool kNormals, bool kScaled>
void skin(const DualQuatSkinningJob& job) {
  const DualQuat* palette = job.palette.data();
  const std::size_t n = job.positions.size();
  for (std::size_t v = 0; v < n; ++v) {
    const u16vec4 j = job.joints[v];
    const vec4 w = normalizedWeights(job.weights[v]);
    const DualQuat b = blend(palette, j, w);
    vec3 p = job.positions[v];
    mat4 s(1.0f);
    if constexpr (kScaled) {
      const mat4* sc = job.scale.data();
      s = sc[j.x] * w.x + sc[j.y] * w.y + sc[j.z] * w.z + sc[j.w] * w.w;
      p = vec3(s[0] * p.x + s[1] * p.y + s[2] * p.z + s[3]);
    }
    job.out_positions[v] = transformPoint(b, p);
    if constexpr (kNormals) {
      vec3 nv = job.normals[v];
      if constexpr (kScaled) nv = vec3(s[0] * nv.x + s[1] * nv.y + s[2] * nv.z);
      const vec3 n3 = rotateVector(b.real, nv);
      const float len = std::sqrt(glm::dot(n3, n3));
      job.out_normals[v] = len > 0.0f ? n3 / len : vec3(0.0f, 1.0f, 0.0f);
    }
  }
}

}  // namespace

bool DualQuatSkinningJob::validate() const {
  if (!scale.empty() && scale.size() != palette.size()) return false;
  return SkinningSpans::validate(palette.size());
}

bool DualQuatSkinningJob::run() const {
  if (!validate()) return false;
  const bool normals_on = !normals.empty(), scaled = !scale.empty();
  if (normals_on && scaled) skin<true, true>(*this);
  else if (normals_on) skin<true, false>(*this);
  else if (scaled) skin<false, true>(*this);
  else skin<false, false>(*this);
  return true;
}

DualQuatSkinningJob DualQuatSkinningJob::forMesh(const MeshData& mesh) {
  DualQuatSkinningJob job;
  static_cast<SkinningSpans&>(job) = SkinningSpans::forMesh(mesh);
  return job;
}

}  // namespace ossa::anim
