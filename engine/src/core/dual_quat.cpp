#include "ossa/core/dual_quat.hpp"

#include <cmath>

namespace ossa {
namespace {

// Quaternion product on (xyz, w) vec4s.
vec4 qmul(const vec4& a, const vec4& b) {
  const vec3 av(a), bv(b);
  const vec3 v = a.w * bv + b.w * av + glm::cross(av, bv);
  return vec4(v, a.w * b.w - glm::dot(av, bv));
}

}  // namespace

DualQuat dualQuatFromRigid(const mat4& rigid) {
  const quat r = glm::quat_cast(mat3(rigid));  // unit for a rotation matrix
  DualQuat q;
  q.real = glm::normalize(vec4(r.x, r.y, r.z, r.w));
  q.dual = 0.5f * qmul(vec4(vec3(rigid[3]), 0.0f), q.real);
  return q;
}

mat4 rigidFromDualQuat(const DualQuat& q) {
  mat4 m = glm::mat4_cast(quat(q.real.w, q.real.x, q.real.y, q.real.z));
  m[3] = vec4(transformPoint(q, vec3(0.0f)), 1.0f);
  return m;
}

DualQuat operator*(const DualQuat& a, const DualQuat& b) {
  return {qmul(a.real, b.real), qmul(a.real, b.dual) + qmul(a.dual, b.real)};
}

vec3 rotateVector(const vec4& real, const vec3& v) {
  const vec3 r(real);
  return v + 2.0f * glm::cross(r, glm::cross(r, v) + real.w * v);
}

vec3 transformPoint(const DualQuat& q, const vec3& p) {
  const vec3 r(q.real), d(q.dual);
  const vec3 t = 2.0f * (q.real.w * d - q.dual.w * r + glm::cross(r, d));
  return rotateVector(q.real, p) + t;
}

bool splitRotation(const mat4& m, mat4& rot) {
  const vec3 c0(m[0]), c1(m[1]);
  const float ly = glm::dot(c1, c1);
  if (!(ly > 1e-20f) || !std::isfinite(ly)) return false;
  const vec3 y = c1 / std::sqrt(ly);
  const vec3 xo = c0 - glm::dot(c0, y) * y;
  const float lx = glm::dot(xo, xo);
  if (!(lx > 1e-20f) || !std::isfinite(lx)) return false;
  const vec3 x = xo / std::sqrt(lx);
  rot = mat4(vec4(x, 0.0f), vec4(y, 0.0f), vec4(glm::cross(x, y), 0.0f), vec4(vec3(m[3]), 1.0f));
  return std::isfinite(m[3].x + m[3].y + m[3].z);
}

bool isRigid(const mat4& m) {
  const vec3 c0(m[0]), c1(m[1]), c2(m[2]);
  constexpr float kEps = 1e-5f;
  const bool unit = std::abs(glm::dot(c0, c0) - 1.0f) < kEps && std::abs(glm::dot(c1, c1) - 1.0f) < kEps &&
                    std::abs(glm::dot(c2, c2) - 1.0f) < kEps;
  const bool orthogonal = std::abs(glm::dot(c0, c1)) < kEps && std::abs(glm::dot(c0, c2)) < kEps &&
                          std::abs(glm::dot(c1, c2)) < kEps;
  return unit && orthogonal && glm::dot(glm::cross(c0, c1), c2) > 0.0f && std::isfinite(m[3].x + m[3].y + m[3].z);
}

}  // namespace ossa
