#include "ossa/anim/local_to_model_job.hpp"

#include "simd4.hpp"

namespace ossa::anim {
namespace {

using simd::F4;
using simd::splat;

inline float constant(float x, float) { return x; }
inline F4 constant(float x, F4) { return splat(x); }

// R * S of toMatrix(): glm::mat4_cast(q) columns scaled by s, entries r[3 * column + row].
// T is float or F4 (four joints, lane by lane the same operations, so the same floats).
template <class T>
void rotationScale(T qx, T qy, T qz, T qw, T sx, T sy, T sz, T (&r)[9]) {
  const T one = constant(1.0f, qx), two = constant(2.0f, qx);
  const T qxx = qx * qx, qyy = qy * qy, qzz = qz * qz;
  const T qxz = qx * qz, qxy = qx * qy, qyz = qy * qz;
  const T qwx = qw * qx, qwy = qw * qy, qwz = qw * qz;
  r[0] = (one - two * (qyy + qzz)) * sx;
  r[1] = (two * (qxy + qwz)) * sx;
  r[2] = (two * (qxz - qwy)) * sx;
  r[3] = (two * (qxy - qwz)) * sy;
  r[4] = (one - two * (qxx + qzz)) * sy;
  r[5] = (two * (qyz + qwx)) * sy;
  r[6] = (two * (qxz + qwy)) * sz;
  r[7] = (two * (qyz - qwx)) * sz;
  r[8] = (one - two * (qxx + qyy)) * sz;
}

// R * S of up to four joints at once: rs[entry][joint].
void rotationScale4(const Trs* local, std::size_t count, float (&rs)[9][4]) {
  Trs pad[4];  // identity beyond count
  if (count < 4) {
    for (std::size_t j = 0; j < count; ++j) pad[j] = local[j];
    local = pad;
  }
  F4 c[10];
  simd::loadTrs4(local, c);
  F4 r[9];
  rotationScale(c[3], c[4], c[5], c[6], c[7], c[8], c[9], r);
  for (int e = 0; e < 9; ++e) simd::store(rs[e], r[e]);
}

// out = parent * toMatrix(trs) given R*S (lane `l` of rs), using that T*R*S
// has columns (R*S)_j with w = 0 and (t, 1): each output column is a sum of
// three (four) parent columns. Same products and the same order of additions
// as glm's mat4 * mat4 without the terms that multiply a zero, so the result
// is the same (four rows per operation: glm's vec4 is scalar code).
inline void composeColumns(const mat4& parent, const float (&rs)[9][4], std::size_t l, const vec3& t, mat4& out) {
  const float* pp = &parent[0][0];
  const F4 p0 = simd::load(pp), p1 = simd::load(pp + 4), p2 = simd::load(pp + 8), p3 = simd::load(pp + 12);
  float* o = &out[0][0];
  simd::store(o, p0 * splat(rs[0][l]) + p1 * splat(rs[1][l]) + p2 * splat(rs[2][l]));
  simd::store(o + 4, p0 * splat(rs[3][l]) + p1 * splat(rs[4][l]) + p2 * splat(rs[5][l]));
  simd::store(o + 8, p0 * splat(rs[6][l]) + p1 * splat(rs[7][l]) + p2 * splat(rs[8][l]));
  simd::store(o + 12, p0 * splat(t.x) + p1 * splat(t.y) + p2 * splat(t.z) + p3);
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
  const std::size_t n = output.size();
  for (std::size_t first = 0; first < n; first += 4) {
    const std::size_t count = n - first < 4 ? n - first : 4;
    alignas(16) float rs[9][4];
    rotationScale4(local.data() + first, count, rs);  // four joints' R*S in one pass
    for (std::size_t l = 0; l < count; ++l) {
      const std::size_t i = first + l;
      const std::int32_t p = parents[i];
      const mat4& parent = p < 0 ? root : output[static_cast<std::size_t>(p)];
      if (all || animated[i])
        composeColumns(parent, rs, l, local[i].translation, output[i]);
      else
        output[i] = parent * rest_matrix[i];
    }
  }
  return true;
}

}  // namespace ossa::anim
