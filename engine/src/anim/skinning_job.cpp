#include "ossa/anim/skinning_job.hpp"

#include <algorithm>
#include <cmath>

#include "ossa/assets/model_asset.hpp"

namespace ossa::anim {
namespace {

// One vertex at a time, the shader's order of operations (skinning.glsl):
// blend the four palette matrices column by column, then one matrix x vector
// for the position (w = 1) and one for the normal (w = 0). Only the xyz rows
// matter, but a column is one 4-wide register, so all four are blended.
template <bool kNormals>
void skin(const SkinningJob& job) {
  const mat4* palette = job.palette.data();
  const std::size_t n = job.positions.size();
  for (std::size_t v = 0; v < n; ++v) {
    const u16vec4 j = job.joints[v];
    const vec4 w = job.weights[v];
    const mat4& a = palette[j.x];
    const mat4& b = palette[j.y];
    const mat4& c = palette[j.z];
    const mat4& d = palette[j.w];
    const vec4 c0 = a[0] * w.x + b[0] * w.y + c[0] * w.z + d[0] * w.w;
    const vec4 c1 = a[1] * w.x + b[1] * w.y + c[1] * w.z + d[1] * w.w;
    const vec4 c2 = a[2] * w.x + b[2] * w.y + c[2] * w.z + d[2] * w.w;
    const vec4 c3 = a[3] * w.x + b[3] * w.y + c[3] * w.z + d[3] * w.w;
    const vec3 p = job.positions[v];
    const vec4 sp = c0 * p.x + c1 * p.y + c2 * p.z + c3;
    job.out_positions[v] = vec3(sp);
    if constexpr (kNormals) {
      const vec3 nv = job.normals[v];
      const vec4 sn = c0 * nv.x + c1 * nv.y + c2 * nv.z;
      const vec3 n3(sn);
      const float len = std::sqrt(glm::dot(n3, n3));
      job.out_normals[v] = len > 0.0f ? n3 / len : vec3(0.0f, 1.0f, 0.0f);
    }
  }
}

}  // namespace

bool SkinningJob::validate() const { return SkinningSpans::validate(palette.size()); }

bool SkinningJob::run() const {
  if (!validate()) return false;
  if (normals.empty())
    skin<false>(*this);
  else
    skin<true>(*this);
  return true;
}

SkinningJob SkinningJob::forMesh(const MeshData& mesh) {
  SkinningJob job;
  static_cast<SkinningSpans&>(job) = SkinningSpans::forMesh(mesh);
  return job;
}

}  // namespace ossa::anim
