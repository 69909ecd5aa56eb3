#include "ossa/anim/blend_job.hpp"

#include <algorithm>

#include "ossa/anim/interpolate.hpp"
#include "simd4.hpp"

namespace ossa::anim {
namespace {

using simd::F4;
using simd::splat;

// glm::dot of two quaternions, lane by lane in glm's order: (w + x) + (y + z).
inline F4 dot4(const F4* a, const F4* b) { return (a[3] * b[3] + a[0] * b[0]) + (a[1] * b[1] + a[2] * b[2]); }

// slerp() of four rotations (components 3..6: x y z w) at t, its polynomial
// branch lane by lane in the same operations; lanes over 120 degrees apart
// (its trigonometric branch) go through slerp() itself.
void slerp4(const F4 (&a)[10], const F4 (&b)[10], const simd::SlerpPoly& poly, float t, F4 (&out)[10]) {
  const F4* qa = a + 3;
  F4 qb[4];
  const F4 x0 = dot4(qa, b + 3);
  for (int i = 0; i < 4; ++i) qb[i] = simd::flipSign(b[3 + i], x0);  // shortest arc
  const F4 x = simd::min(simd::flipSign(x0, x0), splat(1.0f));
  F4 cd, ct;
  simd::slerpWeights(x, poly, cd, ct);
  F4 r[4];
  for (int i = 0; i < 4; ++i) r[i] = qa[i] * cd + qb[i] * ct;
  const F4 inv = splat(1.0f) / simd::sqrt(dot4(r, r));
  for (int i = 0; i < 4; ++i) out[3 + i] = r[i] * inv;
  const int far = simd::lessMask(x, splat(0.5f));
  if (far == 0) return;
  alignas(16) float la[4][4], lb[4][4], lo[4][4];
  for (int i = 0; i < 4; ++i) {
    simd::store(la[i], a[3 + i]);
    simd::store(lb[i], b[3 + i]);
    simd::store(lo[i], out[3 + i]);
  }
  for (int l = 0; l < 4; ++l) {
    if (!(far & (1 << l))) continue;
    const quat q = slerp(quat(la[3][l], la[0][l], la[1][l], la[2][l]), quat(lb[3][l], lb[0][l], lb[1][l], lb[2][l]), t);
    lo[0][l] = q.x;
    lo[1][l] = q.y;
    lo[2][l] = q.z;
    lo[3][l] = q.w;
  }
  for (int i = 0; i < 4; ++i) out[3 + i] = simd::load(lo[i]);
}

// output[0..4) = mix(a, b, t) of four joints; all loads before any store, so
// output may alias a or b.
void blend4(const Trs* a, const Trs* b, const simd::SlerpPoly& poly, float t, Trs* output) {
  F4 ca[10], cb[10], out[10];
  simd::loadTrs4(a, ca);
  simd::loadTrs4(b, cb);
  for (int e : {0, 1, 2, 7, 8, 9}) out[e] = ca[e] + (cb[e] - ca[e]) * poly.t;  // lerp(), lane by lane
  slerp4(ca, cb, poly, t, out);
  Trs* const dst[4] = {output, output + 1, output + 2, output + 3};
  simd::storeTrs4(out, dst);
}

}  // namespace

bool BlendJob::validate() const {
  return a.size() == b.size() && output.size() == a.size() && weight >= 0.0f && weight <= 1.0f;
}

bool BlendJob::run() const {
  if (!validate()) return false;
  if (weight == 0.0f || weight == 1.0f) {  // exactly one pose
    const std::span<const Trs> src = weight == 0.0f ? a : b;
    if (src.data() != output.data()) std::copy(src.begin(), src.end(), output.begin());
    return true;
  }
  std::size_t i = 0;
  const simd::SlerpPoly poly(weight);  // every joint blends at `weight`
  for (; i + 4 <= output.size(); i += 4) blend4(a.data() + i, b.data() + i, poly, weight, output.data() + i);
  for (; i < output.size(); ++i) {
    Trs r;
    r.translation = lerp(a[i].translation, b[i].translation, weight);
    r.rotation = slerp(a[i].rotation, b[i].rotation, weight);
    r.scale = lerp(a[i].scale, b[i].scale, weight);
    output[i] = r;
  }
  return true;
}

}  // namespace ossa::anim
