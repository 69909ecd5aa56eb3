#include "ossa/anim/sampling_job.hpp"

#include <algorithm>

#include "ossa/anim/interpolate.hpp"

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

}  // namespace

bool SamplingJob::validate() const {
  return clip != nullptr && rest.size() == clip->jointCount() && output.size() == rest.size();
}

bool SamplingJob::run() const {
  if (!validate()) return false;
  const AnimationClip& c = *clip;
  if (c.joints_.size() != output.size()) std::copy(rest.begin(), rest.end(), output.begin());
  const float* tt = c.t_times_.data();
  const float* rt = c.r_times_.data();
  const float* st = c.s_times_.data();
  for (const AnimationClip::Joint& j : c.joints_) {
    const std::size_t node = static_cast<std::size_t>(j.node);
    Trs& o = output[node];
    o.translation = j.translation.count
                        ? sampleVec(tt + j.translation.first, c.t_values_.data() + j.translation.first,
                                    j.translation.count, j.translation.inv_step, time, j.translation.interpolation)
                        : rest[node].translation;
    o.rotation = j.rotation.count
                     ? sampleQuat(rt + j.rotation.first, c.r_values_.data() + j.rotation.first,
                                  c.r_ortho_.data() + j.rotation.first, c.r_angle_.data() + j.rotation.first,
                                  j.rotation.count, j.rotation.inv_step, time, j.rotation.interpolation)
                     : rest[node].rotation;
    o.scale = j.scale.count ? sampleVec(st + j.scale.first, c.s_values_.data() + j.scale.first, j.scale.count,
                                        j.scale.inv_step, time, j.scale.interpolation)
                            : rest[node].scale;
  }
  return true;
}

}  // namespace ossa::anim
