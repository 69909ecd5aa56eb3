#include "ossa/anim/root_motion.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "ossa/anim/sampling_job.hpp"

namespace ossa::anim {
namespace {

constexpr float kTwoPi = 6.28318530717958647f;

float wrapAngle(float a) { return std::remainder(a, kTwoPi); }

// v turned by `yaw` about +Y (right-handed: +X towards -Z for a positive angle).
vec3 turn(float yaw, const vec3& v) {
  const float c = std::cos(yaw), s = std::sin(yaw);
  return {c * v.x + s * v.z, v.y, -s * v.x + c * v.z};
}

// Local matrix of joint j as LocalToModelJob composes it.
mat4 localOf(std::span<const Trs> pose, std::span<const mat4> rest_matrix, std::span<const std::uint8_t> animated,
             std::size_t j) {
  return animated[j] ? toMatrix(pose[j]) : rest_matrix[j];
}

// The model matrix of `joint`'s parent (identity for a root) from `pose`.
mat4 parentModel(std::span<const Trs> pose, std::span<const std::int32_t> parents, std::span<const mat4> rest_matrix,
                 std::span<const std::uint8_t> animated, std::int32_t joint) {
  mat4 m(1.0f);
  std::size_t steps = 0;
  for (std::int32_t p = parents[static_cast<std::size_t>(joint)]; p >= 0 && steps <= parents.size(); ++steps) {
    m = localOf(pose, rest_matrix, animated, static_cast<std::size_t>(p)) * m;
    p = parents[static_cast<std::size_t>(p)];
  }
  return m;
}

// T of a model matrix: its origin (y dropped unless full) and the twist of its rotation about +Y.
Motion groundMotion(const mat4& m, bool full) {
  mat3 r(m);
  for (int c = 0; c < 3; ++c) {
    const float len = glm::length(r[c]);
    if (len > 0.0f) r[c] /= len;
  }
  const quat q = glm::quat_cast(r);
  Motion out;
  out.translation = full ? vec3(m[3]) : vec3(m[3].x, 0.0f, m[3].z);
  out.yaw = wrapAngle(2.0f * std::atan2(q.y, q.w));
  return out;
}

// m^k by squaring (k may be negative).
Motion power(Motion m, long k) {
  if (k < 0) {
    m = inverse(m);
    k = -k;
  }
  Motion r;
  for (; k > 0; k >>= 1) {
    if (k & 1) r = compose(r, m);
    m = compose(m, m);
  }
  return r;
}

std::size_t depth(std::span<const std::int32_t> parents, std::size_t j) {
  std::size_t d = 0;
  for (std::int32_t p = parents[j]; p >= 0 && d <= parents.size(); p = parents[static_cast<std::size_t>(p)]) ++d;
  return d;
}

}  // namespace

Motion compose(const Motion& a, const Motion& b) {
  return {a.translation + turn(a.yaw, b.translation), wrapAngle(a.yaw + b.yaw)};
}

Motion inverse(const Motion& m) { return {-turn(-m.yaw, m.translation), wrapAngle(-m.yaw)}; }

mat4 motionMatrix(const Motion& m) {
  return glm::translate(mat4(1.0f), m.translation) * glm::rotate(mat4(1.0f), m.yaw, vec3(0.0f, 1.0f, 0.0f));
}

Motion addScaled(const Motion& a, const Motion& b, float w) {
  return {a.translation + b.translation * w, wrapAngle(a.yaw + b.yaw * w)};
}

std::int32_t defaultRootMotionJoint(const AnimationClip& clip, const SkeletonData& skeleton) {
  std::int32_t best = -1;
  std::size_t best_depth = 0;
  for (std::size_t j = 0; j < skeleton.size() && j < clip.jointCount(); ++j) {
    if (clip.translationKeys(j) < 2) continue;
    const std::size_t d = depth(skeleton.parents, j);
    if (best < 0 || d < best_depth) {
      best = static_cast<std::int32_t>(j);
      best_depth = d;
    }
  }
  return best;
}

Result<std::int32_t> rootMotionJoint(const AnimationClip& clip, const SkeletonData& skeleton, std::string_view name) {
  if (!name.empty()) {
    const std::int32_t j = skeleton.find(name);
    if (j < 0) return makeError(Errc::not_found, "root motion: the skeleton has no joint named '" + std::string(name) + "'");
    return j;
  }
  const std::int32_t j = defaultRootMotionJoint(clip, skeleton);
  if (j < 0) return makeError(Errc::not_found, "root motion: clip '" + clip.name() + "' keys no joint's translation");
  return j;
}

void rootChain(std::span<const std::int32_t> parents, std::int32_t joint, std::span<std::uint8_t> chain) {
  std::fill(chain.begin(), chain.end(), std::uint8_t{0});
  std::size_t steps = 0;
  for (std::int32_t p = joint; p >= 0 && steps <= parents.size(); ++steps) {
    chain[static_cast<std::size_t>(p)] = 1;
    p = parents[static_cast<std::size_t>(p)];
  }
}

bool clipMoves(const AnimationClip& clip, const SkeletonData& skeleton, float fraction) {
  const std::int32_t j = defaultRootMotionJoint(clip, skeleton);
  if (j < 0 || skeleton.size() != clip.jointCount()) return false;
  std::vector<Trs> pose(skeleton.rest);
  const std::vector<std::uint8_t> none(skeleton.size(), 0);  // every joint at its rest matrix
  auto model = [&](bool rest, float t) {
    if (!rest) SamplingJob{&clip, t, skeleton.rest, pose}.run();
    const std::span<const std::uint8_t> animated = rest ? std::span<const std::uint8_t>(none) : clip.animated();
    return parentModel(pose, skeleton.parents, skeleton.rest_matrix, animated, j) *
           localOf(pose, skeleton.rest_matrix, animated, static_cast<std::size_t>(j));
  };
  const float height = model(true, 0.0f)[3].y;
  const vec3 a = vec3(model(false, clip.start())[3]), b = vec3(model(false, clip.end())[3]);
  return glm::length(vec2(b.x - a.x, b.z - a.z)) > fraction * (height > 0.0f ? height : 1.0f);
}

bool RootMotionJob::validate() const {
  const std::size_t n = parents.size();
  return clip && delta && clip->jointCount() == n && rest.size() == n && rest_matrix.size() == n &&
         chain.size() == n && pose.size() == n && scratch.size() == n && joint >= 0 &&
         static_cast<std::size_t>(joint) < n;
}

bool RootMotionJob::run() const {
  if (!validate()) return false;
  const auto animated = clip->animated();
  const std::size_t r = static_cast<std::size_t>(joint);
  auto motionOf = [&](std::span<const Trs> p) {
    return groundMotion(parentModel(p, parents, rest_matrix, animated, joint) * localOf(p, rest_matrix, animated, r),
                        full_translation);
  };
  auto motionAt = [&](float t) {
    SamplingJob{clip, t, rest, scratch, chain}.run();
    return motionOf(scratch);
  };
  const float s = clip->start(), e = clip->end(), dur = e - s;
  const Motion start_inv = inverse(motionAt(s));
  const Motion u1 = compose(motionOf(pose), start_inv);
  float t0 = time - advanced;  // unwrapped
  long k = 0;                  // forward crossings of e (negative: backward crossings of s)
  if (loop && dur > 0.0f) {
    const float cycles = std::floor((t0 - s) / dur);
    t0 -= cycles * dur;
    k = -static_cast<long>(cycles);
  }
  t0 = std::clamp(t0, s, std::max(s, e));
  Motion d = inverse(compose(motionAt(t0), start_inv));
  if (k != 0) d = compose(d, power(compose(motionAt(e), start_inv), k));
  *delta = compose(d, u1);
  // In place: L' = P^-1 U(t1)^-1 P L.
  const mat4 parent = parentModel(pose, parents, rest_matrix, animated, joint);
  pose[r] = decompose(glm::inverse(parent) * motionMatrix(inverse(u1)) * parent * localOf(pose, rest_matrix, animated, r));
  return true;
}

}  // namespace ossa::anim
