#pragma once
// ClipSampler: one clip at one time, sampled a joint or a group of four at a time, the
// floats SamplingJob writes. SamplingJob samples a whole pose with it; LayerBlendJob
// samples a layer's clip group by group into its accumulator, no pose written or read.
#include <algorithm>
#include <cstdint>
#include <span>

#include "ossa/anim/clip.hpp"
#include "ossa/anim/interpolate.hpp"
#include "ossa/anim/soa_pose.hpp"
#include "simd4.hpp"

namespace ossa::anim::detail {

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

OSSA_F4_INLINE vec3 sampleVec(const float* times, const vec3* values, std::uint32_t n, float inv_step, float t,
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
OSSA_F4_INLINE void sinCos(float x, float& s, float& c) {
  const float x2 = x * x;
  s = x * (1.0f + x2 * (-1.0f / 6 + x2 * (1.0f / 120 + x2 * (-1.0f / 5040 + x2 * (1.0f / 362880 + x2 * (-1.0f / 39916800))))));
  c = 1.0f + x2 * (-0.5f + x2 * (1.0f / 24 + x2 * (-1.0f / 720 + x2 * (1.0f / 40320 + x2 * (-1.0f / 3628800 + x2 * (1.0f / 479001600))))));
}

// True slerp on the shortest arc from the interval's precomputed plane
// (AnimationClip::bind): a cos(alpha theta) + c sin(alpha theta), a unit
// quaternion by construction (a and c are orthonormal).
OSSA_F4_INLINE quat sampleQuat(const float* times, const quat* values, const quat* ortho, const float* angle, std::uint32_t n,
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

// One group of four joints at the interval: lerp T and S, slerp R (Eberly's polynomial for
// all four lanes; a lane whose keys are over 120 degrees apart, dot < 0.5, rare, is redone
// by the scalar slerp(), which also takes the shortest arc).
template <class Keys>
OSSA_F4_INLINE void interpolateGroup(const Keys& keys, const simd::SlerpPoly& poly, F4 (&out)[kComponents]) {
  for (std::size_t e : {0, 1, 2, 7, 8, 9}) out[e] = keys.lerp(e, poly.t);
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
  simd::redoFarLanes(a, b, poly.t, simd::lessMask(x, simd::splat(0.5f)), out + 3);
}

/// Up to four Trs from p as lanes (T xyz, R xyzw, S xyz); lanes past `count` are identity.
OSSA_F4_INLINE void loadLanes(const Trs* p, std::size_t count, F4 (&c)[kComponents]) {
  if (count == kLanes) return simd::loadTrs4(p, c);
  Trs pad[kLanes];
  std::copy(p, p + count, pad);
  simd::loadTrs4(pad, c);
}

/// Four joints' components as lanes, from floats just written (a Trs at p[l] + e * stride[l]
/// for component e): the floats are read one by one, which store forwarding serves, where
/// loadTrs4's wide loads would wait for the stores to land.
OSSA_F4_INLINE void gatherLanes(const float* const (&p)[kLanes], const std::size_t (&stride)[kLanes],
                                F4 (&out)[kComponents]) {
  for (std::size_t e = 0; e < kComponents; ++e)
    out[e] = simd::set(p[0][e * stride[0]], p[1][e * stride[1]], p[2][e * stride[2]], p[3][e * stride[3]]);
}

class ClipSampler {
 public:
  /// `clip` at `time`: a key grid's interval is located here, once.
  ClipSampler(const AnimationClip& clip, float time)
      : c_(&clip), k_(clip.keys_.get()), time_(time), poly_(gridAlpha(*k_, time)) {}

  bool grid() const { return c_->keyGrid(); }

  /// Key grid: group gi's four lanes (Keys::joints[4 gi + lane]).
  OSSA_F4_INLINE void gridGroup(std::size_t gi, F4 (&out)[kComponents]) const {
    const AnimationClip::Grid& g = k_->grid;
    const std::size_t row = g.groups * kBlock, at = gi * kBlock;  // values per key; the group's
    if (g.qvalues.empty())
      interpolateGroup(FloatKeys{g.values.data() + k0_ * row + at, g.values.data() + k1_ * row + at}, poly_, out);
    else
      interpolateGroup(QuantKeys{g.qvalues.data() + k0_ * row + at, g.qvalues.data() + k1_ * row + at,
                                 g.offset.data() + at, g.step.data() + at},
                       poly_, out);
  }
  /// Channels: the clip's joint `j` (Keys::joints[j]) into `o`, rest's value for a channel without
  /// keys (`o` is not `rest`).
  OSSA_F4_INLINE void joint(std::size_t j, const Trs& rest, Trs& o) const {
    const AnimationClip::Keys& c = *k_;
    const AnimationClip::Joint& jt = c.joints[j];
    const AnimationClip::Channel &t = jt.translation, &r = jt.rotation, &s = jt.scale;
    o.translation = t.count ? sampleVec(c.t_times.data() + t.first, c.t_values.data() + t.first, t.count,
                                        t.inv_step, time_, t.interpolation)
                            : rest.translation;
    o.rotation = r.count ? sampleQuat(c.r_times.data() + r.first, c.r_values.data() + r.first,
                                      c.r_ortho.data() + r.first, c.r_angle.data() + r.first, r.count,
                                      r.inv_step, time_, r.interpolation)
                         : rest.rotation;
    o.scale = s.count ? sampleVec(c.s_times.data() + s.first, c.s_values.data() + s.first, s.count, s.inv_step,
                                  time_, s.interpolation)
                      : rest.scale;
  }
  /// The same into lane `lane` of a SoA group (each component written in place).
  OSSA_F4_INLINE void joint(std::size_t j, const Trs& rest, SoaTrs& o, std::size_t lane) const {
    const AnimationClip::Keys& c = *k_;
    const AnimationClip::Joint& jt = c.joints[j];
    const AnimationClip::Channel &t = jt.translation, &r = jt.rotation, &s = jt.scale;
    const vec3 tv = t.count ? sampleVec(c.t_times.data() + t.first, c.t_values.data() + t.first, t.count,
                                        t.inv_step, time_, t.interpolation)
                            : rest.translation;
    o.c[0][lane] = tv.x;
    o.c[1][lane] = tv.y;
    o.c[2][lane] = tv.z;
    const quat rv = r.count ? sampleQuat(c.r_times.data() + r.first, c.r_values.data() + r.first,
                                         c.r_ortho.data() + r.first, c.r_angle.data() + r.first, r.count,
                                         r.inv_step, time_, r.interpolation)
                            : rest.rotation;
    o.c[3][lane] = rv.x;
    o.c[4][lane] = rv.y;
    o.c[5][lane] = rv.z;
    o.c[6][lane] = rv.w;
    const vec3 sv = s.count ? sampleVec(c.s_times.data() + s.first, c.s_values.data() + s.first, s.count,
                                        s.inv_step, time_, s.interpolation)
                            : rest.scale;
    o.c[7][lane] = sv.x;
    o.c[8][lane] = sv.y;
    o.c[9][lane] = sv.z;
  }
  /// Skeleton joints [first, first + count) (count <= 4) as lanes: animated ones sampled,
  /// the others rest's; lanes past count are identity. `rest` is the whole rest pose. Only
  /// the lanes set in `need` (bit per lane) are sure to be so: the others may hold any value
  /// (the channels leave them at the identity unsampled).
  void lanes(std::size_t first, std::size_t count, int need, std::span<const Trs> rest, F4 (&out)[kComponents]) const;

 private:
  // The grid's interval at t: k0_, k1_ (the end key twice outside the keys) and its alpha.
  float gridAlpha(const AnimationClip::Keys& keys, float t) {
    const AnimationClip::Grid& g = keys.grid;
    if (g.times.empty()) return 0.0f;
    std::uint32_t k = 0;
    float alpha = 0.0f;
    if (locate(g.times.data(), static_cast<std::uint32_t>(g.times.size()), g.inv_step, t, Interpolation::linear, k,
               alpha)) {
      k0_ = k;
      k1_ = k + 1;
      return alpha;
    }
    k0_ = k1_ = k;
    return 0.0f;
  }
  void gridLanes(std::size_t first, std::size_t count, int need, std::span<const Trs> rest,
                 F4 (&out)[kComponents]) const;
  using Kept = float[kComponents][kLanes];
  /// Grid group `group` interpolated, [component][lane], from the groups kept or into them
  /// (replacing the oldest not in `used`, a bit per kept group, which it adds to).
  Kept& kept(std::int32_t group, int& used) const;

  const AnimationClip* c_;
  const AnimationClip::Keys* k_;  // c_'s bound keys (shared by the clips bound from the same keys)
  float time_;
  std::size_t k0_ = 0, k1_ = 0;
  simd::SlerpPoly poly_;  // every joint interpolates at the interval's alpha
  // gridLanes' groups interpolated (not on the lanes of the skeleton's groups): a cache.
  alignas(16) mutable float kept_[kLanes][kComponents][kLanes];
  mutable std::int32_t kept_group_[kLanes] = {-1, -1, -1, -1};
  mutable std::size_t next_kept_ = 0;
};

}  // namespace ossa::anim::detail
