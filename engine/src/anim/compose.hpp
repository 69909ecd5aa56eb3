#pragma once
// model = parent * toMatrix(local) in the same floats as glm (LocalToModelJob and IkPose).
// R * S of toMatrix() is computed for one joint (float) or four (F4, lane by lane the same
// operations); the product with the parent sums three (four) parent columns per output
// column, the same products and the same order of additions as glm's mat4 * mat4 without
// the terms that multiply a zero, four rows per operation.
#include <cstddef>

#include "simd4.hpp"

namespace ossa::anim::detail {

inline float constant(float x, float) { return x; }
inline simd::F4 constant(float x, simd::F4) { return simd::splat(x); }

/// R * S of toMatrix(): glm::mat4_cast(q) columns scaled by s, r[stride * (3 * column + row)].
template <class T>
OSSA_F4_INLINE void rotationScale(T qx, T qy, T qz, T qw, T sx, T sy, T sz, T* r, std::size_t stride = 1) {
  const T one = constant(1.0f, qx), two = constant(2.0f, qx);
  const T qxx = qx * qx, qyy = qy * qy, qzz = qz * qz;
  const T qxz = qx * qz, qxy = qx * qy, qyz = qy * qz;
  const T qwx = qw * qx, qwy = qw * qy, qwz = qw * qz;
  r[0 * stride] = (one - two * (qyy + qzz)) * sx;
  r[1 * stride] = (two * (qxy + qwz)) * sx;
  r[2 * stride] = (two * (qxz - qwy)) * sx;
  r[3 * stride] = (two * (qxy - qwz)) * sy;
  r[4 * stride] = (one - two * (qxx + qzz)) * sy;
  r[5 * stride] = (two * (qyz + qwx)) * sy;
  r[6 * stride] = (two * (qxz + qwy)) * sz;
  r[7 * stride] = (two * (qyz - qwx)) * sz;
  r[8 * stride] = (one - two * (qxx + qyy)) * sz;
}

/// R * S of four joints from their components as lanes (c[component], T xyz, R xyzw, S xyz).
OSSA_F4_INLINE void rotationScale4(const simd::F4 (&c)[10], float (&rs)[9][4]) {
  simd::F4 r[9];
  rotationScale(c[3], c[4], c[5], c[6], c[7], c[8], c[9], r);
  for (int e = 0; e < 9; ++e) simd::store(rs[e], r[e]);
}

/// R * S of up to four consecutive joints at once: rs[entry][joint] (identity beyond count).
OSSA_F4_INLINE void rotationScale4(const Trs* local, std::size_t count, float (&rs)[9][4]) {
  Trs pad[4];
  if (count < 4) {
    for (std::size_t j = 0; j < count; ++j) pad[j] = local[j];
    local = pad;
  }
  simd::F4 c[10];
  simd::loadTrs4(local, c);
  rotationScale4(c, rs);
}

/// out = parent * (T * R*S), R*S at rs[stride * entry], T = t.
OSSA_F4_INLINE void composeColumns(const mat4& parent, const float* rs, std::size_t stride, const vec3& t, mat4& out) {
  using simd::splat;
  const float* pp = &parent[0][0];
  const simd::F4 p0 = simd::load(pp), p1 = simd::load(pp + 4), p2 = simd::load(pp + 8), p3 = simd::load(pp + 12);
  const auto at = [&](int e) { return splat(rs[stride * std::size_t(e)]); };
  float* o = &out[0][0];
  simd::store(o, p0 * at(0) + p1 * at(1) + p2 * at(2));
  simd::store(o + 4, p0 * at(3) + p1 * at(4) + p2 * at(5));
  simd::store(o + 8, p0 * at(6) + p1 * at(7) + p2 * at(8));
  simd::store(o + 12, p0 * splat(t.x) + p1 * splat(t.y) + p2 * splat(t.z) + p3);
}

/// parent * toMatrix(local), one joint.
OSSA_F4_INLINE void compose(const mat4& parent, const Trs& local, mat4& out) {
  float rs[9];
  const quat& q = local.rotation;
  rotationScale(q.x, q.y, q.z, q.w, local.scale.x, local.scale.y, local.scale.z, rs);
  composeColumns(parent, rs, 1, local.translation, out);
}

}  // namespace ossa::anim::detail
