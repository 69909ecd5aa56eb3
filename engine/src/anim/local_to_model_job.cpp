#include "ossa/anim/local_to_model_job.hpp"

namespace ossa::anim {
namespace {

// out = parent * toMatrix(trs), using that T*R*S has columns (R*S)_j with w = 0
// and (t, 1): each output column is a sum of three (four) parent columns. Same
// products and the same order of additions as glm's mat4 * mat4 without the
// terms that multiply a zero, so the result is the same.
inline void composeTrs(const mat4& parent, const Trs& l, mat4& out) {
  const quat& q = l.rotation;
  const float qxx = q.x * q.x, qyy = q.y * q.y, qzz = q.z * q.z;
  const float qxz = q.x * q.z, qxy = q.x * q.y, qyz = q.y * q.z;
  const float qwx = q.w * q.x, qwy = q.w * q.y, qwz = q.w * q.z;
  // glm::mat4_cast(q) columns, scaled like toMatrix().
  const float r00 = (1.0f - 2.0f * (qyy + qzz)) * l.scale.x, r01 = (2.0f * (qxy + qwz)) * l.scale.x,
              r02 = (2.0f * (qxz - qwy)) * l.scale.x;
  const float r10 = (2.0f * (qxy - qwz)) * l.scale.y, r11 = (1.0f - 2.0f * (qxx + qzz)) * l.scale.y,
              r12 = (2.0f * (qyz + qwx)) * l.scale.y;
  const float r20 = (2.0f * (qxz + qwy)) * l.scale.z, r21 = (2.0f * (qyz - qwx)) * l.scale.z,
              r22 = (1.0f - 2.0f * (qxx + qyy)) * l.scale.z;
  const vec4 p0 = parent[0], p1 = parent[1], p2 = parent[2], p3 = parent[3];
  out[0] = p0 * r00 + p1 * r01 + p2 * r02;
  out[1] = p0 * r10 + p1 * r11 + p2 * r12;
  out[2] = p0 * r20 + p1 * r21 + p2 * r22;
  out[3] = p0 * l.translation.x + p1 * l.translation.y + p2 * l.translation.z + p3;
}

}  // namespace

bool LocalToModelJob::validate() const {
  const std::size_t n = parents.size();
  if (local.size() != n || rest_matrix.size() != n || output.size() != n) return false;
  if (!animated.empty() && animated.size() != n) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (parents[i] >= static_cast<std::int32_t>(i)) return false;  // parent before child
  return true;
}

bool LocalToModelJob::run() const {
  if (!validate()) return false;
  const bool all = animated.empty();
  for (std::size_t i = 0; i < output.size(); ++i) {
    const std::int32_t p = parents[i];
    const mat4& parent = p < 0 ? root : output[static_cast<std::size_t>(p)];
    if (all || animated[i])
      composeTrs(parent, local[i], output[i]);
    else
      output[i] = parent * rest_matrix[i];
  }
  return true;
}

}  // namespace ossa::anim
