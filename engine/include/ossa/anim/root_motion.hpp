#pragma once
// Root motion: a clip's travel, taken out of its pose and given to the entity.
//
// The root-motion joint r (rootMotionJoint()) has the model-space transform M(t) =
// P(t) L_r(t), P the product of its ancestors' local transforms (animated or rest, as
// LocalToModelJob composes them). Its ground motion is the rigid transform
//   T(t) = translate(x, 0, z) . yaw(theta)       (full_translation: translate(x, y, z))
// with (x, y, z) = M(t)'s origin and theta the twist about +Y of M(t)'s rotation
// (swing-twist: theta = 2 atan2(q.y, q.w), q = M's rotation with the scale divided out).
// Relative to the clip's start s, U(t) = T(t) T(s)^-1, so U(s) = identity.
//  - The pose is made in place: M'(t) = U(t)^-1 M(t), i.e. L'_r = P^-1 U(t)^-1 P L_r. At
//    t = s the pose is the clip's own; the joint then stays over the point (and heading)
//    where the clip starts, in model space.
//  - The entity moves by the step's motion D, in model space: world' = world D. A frame
//    that moved the clip time from t0 to t1 by `advanced` seconds (unwrapped) gives
//    D = U(t0)^-1 U(t1) without a wrap; looping over [s, e] with k = the number of times
//    the unwrapped t0 -> t0 + advanced crosses e forwards (negative: s backwards),
//      D = U(t0)^-1 . U(e)^k . U(t1)
//    (k = 1: U(t0)^-1 U(e) . U(s)^-1 U(t1), the "end - previous + current - start" of a
//    wrap), so any speed, negative included, integrates the same path. Then
//    world_k M'(t_k) = world_0 U(t_0)^-1 M(t_k) unwrapped: the skin moves as the clip does.
// Yaw angles are kept in (-pi, pi]. Motion is a ground rigid transform (translate . yaw).
#include <cstdint>
#include <span>
#include <string_view>

#include "ossa/anim/clip.hpp"
#include "ossa/core/math.hpp"
#include "ossa/core/result.hpp"

namespace ossa::anim {

/// translate(translation) . yaw(yaw about +Y, radians).
struct Motion {
  vec3 translation{0.0f};
  float yaw = 0.0f;
};
Motion compose(const Motion& a, const Motion& b);  ///< a . b
Motion inverse(const Motion& m);                   ///< m^-1
mat4 motionMatrix(const Motion& m);                ///< as a matrix
/// The weighted sum of two small motions (the step deltas of a crossfade or of layers):
/// translation a + w b, yaw a + w b (wrapped). The blend of per-player deltas.
Motion addScaled(const Motion& a, const Motion& b, float w);

/// The default root-motion joint of `clip`: the topmost joint (fewest ancestors, then
/// lowest index) whose translation is keyed (two keys or more); -1 when none is.
std::int32_t defaultRootMotionJoint(const AnimationClip& clip, const SkeletonData& skeleton);

/// The root-motion joint: the joint named `name`, or defaultRootMotionJoint() when `name`
/// is empty. Errors: Errc::not_found naming `name` when the skeleton has no such joint,
/// or, for an empty name, when the clip keys no translation.
Result<std::int32_t> rootMotionJoint(const AnimationClip& clip, const SkeletonData& skeleton,
                                     std::string_view name = {});

/// Writes chain[i] = 1 for `joint` and its ancestors, else 0 (chain.size() = skeleton size).
void rootChain(std::span<const std::int32_t> parents, std::int32_t joint, std::span<std::uint8_t> chain);

/// True when the clip travels: its default root-motion joint ends more than `fraction` of
/// its rest height (its model-space y in the rest pose; 1 when that is not positive) away
/// from where it starts, horizontally. A clip that comes back to its start (an in-place
/// cycle, a sway, a turn on the spot, a test animation that goes and returns) does not
/// travel. The default for RootMotion::enabled (`--root-motion on` moves any clip).
/// Allocates a pose (not for per-frame use).
bool clipMoves(const AnimationClip& clip, const SkeletonData& skeleton, float fraction = 0.1f);

/// One player's root motion for one step: the delta D and the in-place pose (see above).
struct RootMotionJob {
  const AnimationClip* clip = nullptr;           ///< required, bound to the skeleton below
  std::span<const std::int32_t> parents;        ///< SkeletonData::parents
  std::span<const Trs> rest;                    ///< SkeletonData::rest
  std::span<const mat4> rest_matrix;            ///< SkeletonData::rest_matrix
  std::int32_t joint = -1;                      ///< the root-motion joint, in range
  std::span<const std::uint8_t> chain;          ///< rootChain() of `joint`
  float time = 0.0f;                            ///< t1, the clip time after the step
  float advanced = 0.0f;                        ///< signed clip seconds of the step (AnimationPlayer::advanced)
  bool loop = true;                             ///< as the player: wrap over [s, e], else clamp
  bool full_translation = false;                ///< keep y in T (RootMotion::full_translation)
  std::span<Trs> pose;                          ///< the clip's pose at `time`; joint made in place
  std::span<Trs> scratch;                       ///< pose-sized; the chain is sampled into it
  Motion* delta = nullptr;                      ///< out: D in model space; required

  bool validate() const;
  /// Writes *delta and pose[joint]; returns validate() (nothing written when false). Never allocates.
  bool run() const;
};

}  // namespace ossa::anim
