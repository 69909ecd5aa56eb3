#include "ossa/anim/sampling_job.hpp"

#include <algorithm>

#include "ossa/anim/interpolate.hpp"
#include "simd4.hpp"

namespace ossa::anim {
namespace {

// Finds the key pair around t in times[0, n): k such that times[k] <= t < times[k+1],
// with alpha in [0, 1). Returns false (use key `k` as is) at or outside the ends.
inline bool locate(const float* times, std::uint32_t n, float inv_step, float t, Interpolation interp,
                   std::uint32_t& k, float& alpha) {
  if (n == 1 || t <= times[0]) { k = 0; return false; }
  if (t >= times[n - 1]) { k = n - 1; return false; }
  // Keys are mostly evenly spaced: guess the interval from t (inv_step, no
  // division), step to it when the guess is near, else binary search (any
  // spacing stays O(log n)).
  std::uint32_t g = static_cast<std::uint32_t>((t - times[0]) * inv_step);
  if (g > n - 2) g = n - 2;
  for (int step = 0; step < 2 && times[g] > t; ++step) --g;      // g >= 0: times[0] < t
  for (int step = 0; step < 2 && times[g + 1] <= t; ++step) ++g;  // g + 1 <= n - 1: t < times[n-1]
  if (times[g] <= t && t < times[g + 1])
    k = g;
  else
    k = static_cast<std::uint32_t>(std::upper_bound(times, times + n, t) - times) - 1;
  if (interp == Interpolation::step) return false;
  alpha = (t - times[k]) / (times[k + 1] - times[k]);
  return true;
}

inline vec3 sampleVec(const float* times, const vec3* values, std::uint32_t n, float inv_step, float t,
                      Interpolation interp) {
  if (n == 1) return values[0];  // constant channel
  std::uint32_t k = 0;
  float alpha = 0.0f;
  if (!locate(times, n, inv_step, t, interp, k, alpha)) return values[k];
  return lerp(values[k], values[k + 1], alpha);
}

// sin(x) and cos(x) for x in [0, pi/2]: Taylor series to x^11 / x^12 in Horner
// form (truncation < 6e-8 at pi/2), so the slerp below stays within a few
// float ulps of the exact one.
inline void sinCos(float x, float& s, float& c) {
  const float x2 = x * x;
  s = x * (1.0f + x2 * (-1.0f / 6 + x2 * (1.0f / 120 + x2 * (-1.0f / 5040 + x2 * (1.0f / 362880 + x2 * (-1.0f / 39916800))))));
  c = 1.0f + x2 * (-0.5f + x2 * (1.0f / 24 + x2 * (-1.0f / 720 + x2 * (1.0f / 40320 + x2 * (-1.0f / 3628800 + x2 * (1.0f / 479001600))))));
}

// True slerp on the shortest arc from the interval's precomputed plane
// (AnimationClip::bind): a cos(alpha theta) + c sin(alpha theta), a unit
// quaternion by construction (a and c are orthonormal).
inline quat sampleQuat(const float* times, const quat* values, const quat* ortho, const float* angle, std::uint32_t n,
                       float inv_step, float t, Interpolation interp) {
  if (n == 1) return values[0];
  std::uint32_t k = 0;
  float alpha = 0.0f;
  if (!locate(times, n, inv_step, t, interp, k, alpha)) return values[k];
  float s, c;
  sinCos(alpha * angle[k], s, c);
  const quat& a = values[k];
  const quat& o = ortho[k];
  return quat(a.w * c + o.w * s, a.x * c + o.x * s, a.y * c + o.y * s, a.z * c + o.z * s);
}

// --- The key grid (AnimationClip::Grid): one interval for all joints, four joints per F4.

using simd::F4;
constexpr std::size_t kLanes = 4, kComponents = 10, kBlock = kLanes * kComponents;

// Component e of one group at the interval's two keys, from a float grid.
struct FloatKeys {
  const float* a;  // the group's block at key k0
  const float* b;  // at key k1
  F4 at0(std::size_t e) const { return simd::load(a + e * kLanes); }
  F4 at1(std::size_t e) const { return simd::load(b + e * kLanes); }
  F4 lerp(std::size_t e, F4 alpha) const {
    const F4 x = at0(e);
    return x + (at1(e) - x) * alpha;
  }
};

// The same from a quantized grid: offset + step * code.
struct QuantKeys {
  const std::uint16_t* a;
  const std::uint16_t* b;
  const float* offset;  // the group's [component][lane] ranges
  const float* step;
  F4 decode(const std::uint16_t* q, std::size_t e) const {
    return simd::load(offset + e * kLanes) + simd::load(step + e * kLanes) * simd::loadU16(q + e * kLanes);
  }
  F4 at0(std::size_t e) const { return decode(a, e); }
  F4 at1(std::size_t e) const { return decode(b, e); }
  /// Interpolates the codes, then decodes once.
  F4 lerp(std::size_t e, F4 alpha) const {
    const F4 x = simd::loadU16(a + e * kLanes), y = simd::loadU16(b + e * kLanes);
    return simd::load(offset + e * kLanes) + simd::load(step + e * kLanes) * (x + (y - x) * alpha);
  }
};

// Slerps the rotation lanes (components 3..6) into out[3..6]: Eberly's
// polynomial for all four lanes; a lane whose keys are over 120 degrees apart
// (dot < 0.5, rare) is redone by the scalar slerp(), which also takes the
// shortest arc.
template <class Keys>
void slerpLanes(const Keys& keys, const simd::SlerpPoly& poly, F4 (&out)[kComponents]) {
  const F4 alpha = poly.t;
  F4 a[4], b[4];
  for (std::size_t i = 0; i < 4; ++i) {
    a[i] = keys.at0(3 + i);
    b[i] = keys.at1(3 + i);
  }
  const F4 x = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  F4 cd, ct;
  simd::slerpWeights(x, poly, cd, ct);
  F4 r[4];
  for (std::size_t i = 0; i < 4; ++i) r[i] = a[i] * cd + b[i] * ct;
  const F4 len = simd::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
  for (std::size_t i = 0; i < 4; ++i) out[3 + i] = r[i] / len;
  simd::redoFarLanes(a, b, alpha, simd::lessMask(x, simd::splat(0.5f)), out + 3);
}

// One group of four joints at the interval: lerp T and S, slerp R, then
// write each real lane's Trs to output[node].
template <class Keys>
void sampleGroup(const Keys& keys, const simd::SlerpPoly& poly, const std::int32_t* nodes, std::span<Trs> output,
                 std::span<const std::uint8_t> joints) {
  Trs* dst[kLanes];
  bool any = false;
  for (std::size_t l = 0; l < kLanes; ++l) {
    const bool write = nodes[l] >= 0 && (joints.empty() || joints[static_cast<std::size_t>(nodes[l])]);
    dst[l] = write ? &output[static_cast<std::size_t>(nodes[l])] : nullptr;
    any = any || write;
  }
  if (!any) return;
  F4 out[kComponents];
  for (std::size_t e : {0, 1, 2, 7, 8, 9}) out[e] = keys.lerp(e, poly.t);
  slerpLanes(keys, poly, out);
  simd::storeTrs4(out, dst);
}

// The whole grid at time t. Before the first key and after the last the
// interval is the end key twice (alpha 0), which lerps and slerps to that key.
template <class Grid>
void sampleGrid(const Grid& g, float t, std::span<Trs> output, std::span<const std::uint8_t> joints) {
  const std::uint32_t n = static_cast<std::uint32_t>(g.times.size());
  std::uint32_t k = 0;
  float alpha = 0.0f;
  std::size_t k0, k1;
  if (locate(g.times.data(), n, g.inv_step, t, Interpolation::linear, k, alpha)) {
    k0 = k;
    k1 = k + 1;
  } else {
    k0 = k1 = k;
    alpha = 0.0f;
  }
  const simd::SlerpPoly w(alpha);  // every joint interpolates at alpha
  const std::size_t row = g.groups * kBlock;  // values per key
  for (std::size_t gi = 0; gi < g.groups; ++gi) {
    const std::size_t at = gi * kBlock;
    const std::int32_t* nodes = g.nodes.data() + gi * kLanes;
    if (g.qvalues.empty())
      sampleGroup(FloatKeys{g.values.data() + k0 * row + at, g.values.data() + k1 * row + at}, w, nodes, output, joints);
    else
      sampleGroup(QuantKeys{g.qvalues.data() + k0 * row + at, g.qvalues.data() + k1 * row + at, g.offset.data() + at,
                            g.step.data() + at},
                  w, nodes, output, joints);
  }
}

}  // namespace

bool SamplingJob::validate() const {
  return clip != nullptr && rest.size() == clip->jointCount() && output.size() == rest.size() &&
         (joints.empty() || joints.size() == rest.size());
}

bool SamplingJob::run() const {
  if (!validate()) return false;
  const AnimationClip::Keys& c = *clip->keys_;
  if (c.joints.size() != output.size()) {
    if (joints.empty())
      std::copy(rest.begin(), rest.end(), output.begin());
    else
      for (std::size_t i = 0; i < output.size(); ++i)
        if (joints[i]) output[i] = rest[i];
  }
  if (clip->keyGrid()) {
    sampleGrid(c.grid, time, output, joints);
    return true;
  }
  const float* tt = c.t_times.data();
  const float* rt = c.r_times.data();
  const float* st = c.s_times.data();
  for (const AnimationClip::Joint& j : c.joints) {
    const std::size_t node = static_cast<std::size_t>(j.node);
    if (!joints.empty() && !joints[node]) continue;
    Trs& o = output[node];
    o.translation = j.translation.count
                        ? sampleVec(tt + j.translation.first, c.t_values.data() + j.translation.first,
                                    j.translation.count, j.translation.inv_step, time, j.translation.interpolation)
                        : rest[node].translation;
    o.rotation = j.rotation.count
                     ? sampleQuat(rt + j.rotation.first, c.r_values.data() + j.rotation.first,
                                  c.r_ortho.data() + j.rotation.first, c.r_angle.data() + j.rotation.first,
                                  j.rotation.count, j.rotation.inv_step, time, j.rotation.interpolation)
                     : rest[node].rotation;
    o.scale = j.scale.count ? sampleVec(st + j.scale.first, c.s_values.data() + j.scale.first, j.scale.count,
                                        j.scale.inv_step, time, j.scale.interpolation)
                            : rest[node].scale;
  }
  return true;
}

}  // namespace ossa::anim
