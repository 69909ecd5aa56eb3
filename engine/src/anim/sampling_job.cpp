#include "ossa/anim/sampling_job.hpp"

#include <algorithm>

#include "ossa/anim/interpolate.hpp"

namespace ossa::anim {
namespace {

// Finds the key pair around t in times[0, n): k such that times[k] <= t < times[k+1],
// with alpha in [0, 1). Returns false (use key `k` as is) at or outside the ends.
inline bool locate(const float* times, std::uint32_t n, float t, Interpolation interp, std::uint32_t& k, float& alpha) {
  if (n == 1 || t <= times[0]) { k = 0; return false; }
  if (t >= times[n - 1]) { k = n - 1; return false; }
  // Keys are mostly evenly spaced: guess the interval from t, step to it when
  // the guess is near, else binary search (any spacing stays O(log n)).
  const float span = times[n - 1] - times[0];
  std::uint32_t g = static_cast<std::uint32_t>((t - times[0]) / span * static_cast<float>(n - 1));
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

inline vec3 sampleVec(const float* times, const vec3* values, std::uint32_t n, float t, Interpolation interp) {
  std::uint32_t k = 0;
  float alpha = 0.0f;
  if (!locate(times, n, t, interp, k, alpha)) return values[k];
  return lerp(values[k], values[k + 1], alpha);
}

inline quat sampleQuat(const float* times, const quat* values, std::uint32_t n, float t, Interpolation interp) {
  std::uint32_t k = 0;
  float alpha = 0.0f;
  if (!locate(times, n, t, interp, k, alpha)) return values[k];
  return slerp(values[k], values[k + 1], alpha);
}

}  // namespace

bool SamplingJob::validate() const {
  return clip != nullptr && rest.size() == clip->jointCount() && output.size() == rest.size();
}

bool SamplingJob::run() const {
  if (!validate()) return false;
  std::copy(rest.begin(), rest.end(), output.begin());
  const AnimationClip& c = *clip;
  for (const AnimationClip::Joint& j : c.joints_) {
    Trs& o = output[static_cast<std::size_t>(j.node)];
    if (j.translation.count)
      o.translation = sampleVec(c.t_times_.data() + j.translation.first, c.t_values_.data() + j.translation.first,
                                j.translation.count, time, j.translation.interpolation);
    if (j.rotation.count)
      o.rotation = sampleQuat(c.r_times_.data() + j.rotation.first, c.r_values_.data() + j.rotation.first,
                              j.rotation.count, time, j.rotation.interpolation);
    if (j.scale.count)
      o.scale = sampleVec(c.s_times_.data() + j.scale.first, c.s_values_.data() + j.scale.first, j.scale.count, time,
                          j.scale.interpolation);
  }
  return true;
}

}  // namespace ossa::anim
