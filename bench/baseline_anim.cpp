// Frozen copy of the animation jobs at commit 1a3a592 (see baseline_anim.hpp).
#include "baseline_anim.hpp"

#include <algorithm>
#include <cmath>

namespace ossa::baseline {
namespace {

template <class T>
void append(const Track<T>& track, std::vector<float>& times, std::vector<T>& values, Clip::Channel& ch) {
  ch.first = static_cast<std::uint32_t>(times.size());
  ch.count = static_cast<std::uint32_t>(track.times.size());
  ch.interpolation = track.interpolation;
  ch.inv_step =
      ch.count > 1 ? static_cast<float>(double(ch.count - 1) / (double(track.times.back()) - track.times.front())) : 0.0f;
  times.insert(times.end(), track.times.begin(), track.times.end());
  values.insert(values.end(), track.values.begin(), track.values.end());
}

void slerpPlane(const quat& a, const quat& b, quat& c, float& theta) {
  const glm::dquat da(a), db0(b);
  double x = glm::dot(da, db0);
  const glm::dquat db = x < 0.0 ? -db0 : db0;
  x = std::min(std::fabs(x), 1.0);
  const glm::dquat d = db - da * x;
  const double len = std::sqrt(glm::dot(d, d));
  if (len < 1e-12) {
    c = quat(0.0f, 0.0f, 0.0f, 0.0f);
    theta = 0.0f;
    return;
  }
  c = quat(d * (1.0 / len));
  theta = static_cast<float>(std::atan2(len, x));
}

inline bool locate(const float* times, std::uint32_t n, float inv_step, float t, Interpolation interp,
                   std::uint32_t& k, float& alpha) {
  if (n == 1 || t <= times[0]) { k = 0; return false; }
  if (t >= times[n - 1]) { k = n - 1; return false; }
  std::uint32_t g = static_cast<std::uint32_t>((t - times[0]) * inv_step);
  if (g > n - 2) g = n - 2;
  for (int step = 0; step < 2 && times[g] > t; ++step) --g;
  for (int step = 0; step < 2 && times[g + 1] <= t; ++step) ++g;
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
  if (n == 1) return values[0];
  std::uint32_t k = 0;
  float alpha = 0.0f;
  if (!locate(times, n, inv_step, t, interp, k, alpha)) return values[k];
  return values[k] + (values[k + 1] - values[k]) * alpha;
}

inline void sinCos(float x, float& s, float& c) {
  const float x2 = x * x;
  s = x * (1.0f + x2 * (-1.0f / 6 + x2 * (1.0f / 120 + x2 * (-1.0f / 5040 + x2 * (1.0f / 362880 + x2 * (-1.0f / 39916800))))));
  c = 1.0f + x2 * (-0.5f + x2 * (1.0f / 24 + x2 * (-1.0f / 720 + x2 * (1.0f / 40320 + x2 * (-1.0f / 3628800 + x2 * (1.0f / 479001600))))));
}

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

inline void composeTrs(const mat4& parent, const Trs& l, mat4& out) {
  const quat& q = l.rotation;
  const float qxx = q.x * q.x, qyy = q.y * q.y, qzz = q.z * q.z;
  const float qxz = q.x * q.z, qxy = q.x * q.y, qyz = q.y * q.z;
  const float qwx = q.w * q.x, qwy = q.w * q.y, qwz = q.w * q.z;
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

std::size_t Clip::keyBytes() const {
  return sizeof(float) * (t_times.size() + r_times.size() + s_times.size() + r_angle.size()) +
         sizeof(vec3) * (t_values.size() + s_values.size()) + sizeof(quat) * (r_values.size() + r_ortho.size());
}

Clip bind(const ClipData& clip, const SkeletonData& skeleton) {
  struct Source { const Track<vec3>* t = nullptr; const Track<quat>* r = nullptr; const Track<vec3>* s = nullptr; };
  std::vector<Source> sources(skeleton.size());
  for (const JointTrack& track : clip.tracks) {
    std::int32_t node = -1;
    if (!track.name.empty())
      node = skeleton.find(track.name);
    else if (track.node >= 0 && static_cast<std::size_t>(track.node) < skeleton.size())
      node = track.node;
    if (node < 0) continue;
    Source& s = sources[static_cast<std::size_t>(node)];
    if (!s.t && !track.translation.empty()) s.t = &track.translation;
    if (!s.r && !track.rotation.empty()) s.r = &track.rotation;
    if (!s.s && !track.scale.empty()) s.s = &track.scale;
  }
  Clip out;
  out.animated.assign(skeleton.size(), 0);
  for (std::size_t n = 0; n < skeleton.size(); ++n) {
    const Source& s = sources[n];
    if (!s.t && !s.r && !s.s) continue;
    Clip::Joint j;
    j.node = static_cast<std::int32_t>(n);
    if (s.t) append(*s.t, out.t_times, out.t_values, j.translation);
    if (s.r) {
      append(*s.r, out.r_times, out.r_values, j.rotation);
      for (std::uint32_t k = j.rotation.first; k < j.rotation.first + j.rotation.count; ++k)
        out.r_values[k] = glm::normalize(out.r_values[k]);
      out.r_ortho.resize(out.r_values.size(), quat(0.0f, 0.0f, 0.0f, 0.0f));
      out.r_angle.resize(out.r_values.size(), 0.0f);
      for (std::uint32_t k = j.rotation.first; k + 1 < j.rotation.first + j.rotation.count; ++k)
        slerpPlane(out.r_values[k], out.r_values[k + 1], out.r_ortho[k], out.r_angle[k]);
    }
    if (s.s) append(*s.s, out.s_times, out.s_values, j.scale);
    out.joints.push_back(j);
    out.animated[n] = 1;
  }
  return out;
}

void sample(const Clip& c, float time, std::span<const Trs> rest, std::span<Trs> output) {
  if (c.joints.size() != output.size()) std::copy(rest.begin(), rest.end(), output.begin());
  const float* tt = c.t_times.data();
  const float* rt = c.r_times.data();
  const float* st = c.s_times.data();
  for (const Clip::Joint& j : c.joints) {
    const std::size_t node = static_cast<std::size_t>(j.node);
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
}

quat slerp(quat a, quat b, float t) {
  float x = glm::dot(a, b);
  if (x < 0.0f) {
    b = -b;
    x = -x;
  }
  if (x > 1.0f) x = 1.0f;
  if (x < 0.5f) {
    const float theta = std::acos(x);
    const float inv = 1.0f / std::sin(theta);
    const float ca = std::sin((1.0f - t) * theta) * inv, cb = std::sin(t * theta) * inv;
    const quat r(a.w * ca + b.w * cb, a.x * ca + b.x * cb, a.y * ca + b.y * cb, a.z * ca + b.z * cb);
    return r * (1.0f / std::sqrt(glm::dot(r, r)));
  }
  constexpr float kOnePlusMu = 1.90110745351730037f;
  constexpr float u[8] = {1.0f / (1 * 3), 1.0f / (2 * 5), 1.0f / (3 * 7), 1.0f / (4 * 9),
                          1.0f / (5 * 11), 1.0f / (6 * 13), 1.0f / (7 * 15), kOnePlusMu / (8 * 17)};
  constexpr float v[8] = {1.0f / 3, 2.0f / 5, 3.0f / 7, 4.0f / 9,
                          5.0f / 11, 6.0f / 13, 7.0f / 15, kOnePlusMu * 8 / 17};
  const float xm1 = x - 1.0f;
  const float d = 1.0f - t;
  const float t2 = t * t, d2 = d * d;
  float ct = 1.0f, cd = 1.0f;
  for (int i = 7; i >= 0; --i) {
    ct = 1.0f + (u[i] * t2 - v[i]) * xm1 * ct;
    cd = 1.0f + (u[i] * d2 - v[i]) * xm1 * cd;
  }
  ct *= t;
  cd *= d;
  const quat r(a.w * cd + b.w * ct, a.x * cd + b.x * ct, a.y * cd + b.y * ct, a.z * cd + b.z * ct);
  return r * (1.0f / std::sqrt(glm::dot(r, r)));
}

void blend(std::span<const Trs> a, std::span<const Trs> b, float weight, std::span<Trs> output) {
  for (std::size_t i = 0; i < output.size(); ++i) {
    if (weight == 0.0f) { output[i] = a[i]; continue; }
    if (weight == 1.0f) { output[i] = b[i]; continue; }
    Trs r;
    r.translation = a[i].translation + (b[i].translation - a[i].translation) * weight;
    r.rotation = slerp(a[i].rotation, b[i].rotation, weight);
    r.scale = a[i].scale + (b[i].scale - a[i].scale) * weight;
    output[i] = r;
  }
}

void localToModel(std::span<const std::int32_t> parents, std::span<const Trs> local,
                  std::span<const mat4> rest_matrix, std::span<const std::uint8_t> animated, const mat4& root,
                  std::span<mat4> output) {
  // The old run() validated its inputs first (the parent-before-child loop); kept for equal cost.
  for (std::size_t i = 0; i < parents.size(); ++i)
    if (parents[i] >= static_cast<std::int32_t>(i)) return;
  const bool all = animated.empty();
  for (std::size_t i = 0; i < output.size(); ++i) {
    const std::int32_t p = parents[i];
    const mat4& parent = p < 0 ? root : output[static_cast<std::size_t>(p)];
    if (all || animated[i])
      composeTrs(parent, local[i], output[i]);
    else
      output[i] = parent * rest_matrix[i];
  }
}

}  // namespace ossa::baseline
