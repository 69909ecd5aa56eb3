#include "ossa/anim/dual_quat_palette_job.hpp"

#include <cmath>

namespace ossa::anim {
namespace {

bool finite(const mat4& m) {
  float s = 0.0f;
  for (int c = 0; c < 4; ++c) s += m[c].x + m[c].y + m[c].z + m[c].w;
  return std::isfinite(s);
}

/// The inverse of a rotation + translation matrix.
mat4 rigidInverse(const mat4& r) {
  const mat3 rt = glm::transpose(mat3(r));
  mat4 m(rt);
  m[3] = vec4(-(rt * vec3(r[3])), 1.0f);
  return m;
}

/// One joint; returns whether `scale` is other than identity.
bool convert(const mat4& p, const mat4& model, const mat4& bind_inverse, DualQuat& dq, mat4& scale) {
  dq = DualQuat{};
  scale = mat4(1.0f);
  if (!finite(p)) return false;  // fallback: the bind pose
  if (isRigid(p)) {
    dq = dualQuatFromRigid(p);
    return false;
  }
  mat4 pose_rot, bind_rot;
  if (!splitRotation(model, pose_rot) || !splitRotation(glm::inverse(bind_inverse), bind_rot)) {
    scale = p;  // fallback (zero scale): the linear matrix itself
    return true;
  }
  const mat4 rigid = pose_rot * rigidInverse(bind_rot);
  dq = dualQuatFromRigid(rigid);
  scale = rigidInverse(rigid) * p;
  scale[0].w = scale[1].w = scale[2].w = 0.0f;  // affine exactly
  scale[3].w = 1.0f;
  return true;
}

}  // namespace

bool DualQuatPaletteJob::validate() const {
  if (!skin) return false;
  const std::size_t n = skin->joints.size();
  if (output.size() != n || scale.size() != n || palette.size() != n || skin->inverse_bind.size() != n) return false;
  for (std::int32_t j : skin->joints)
    if (j < 0 || static_cast<std::size_t>(j) >= model.size()) return false;
  return true;
}

bool DualQuatPaletteJob::run() const {
  if (!validate()) return false;
  bool any = false;
  for (std::size_t i = 0; i < output.size(); ++i) {
    const mat4& m = model[static_cast<std::size_t>(skin->joints[i])];
    any |= convert(palette[i], m, skin->inverse_bind[i] * skin->bind_shape, output[i], scale[i]);
  }
  if (scaled) *scaled = any;
  return true;
}

}  // namespace ossa::anim
