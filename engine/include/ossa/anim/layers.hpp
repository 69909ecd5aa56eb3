#pragma once
// LayerBlendJob: a character's layer stack, override and additive, into one local pose;
// and the joint masks that restrict a layer to part of the skeleton.
//
// Per joint i, with w_k = weight_k * mask_k[i] (mask empty = 1):
//  1. Override layers, in order, as a running weighted mean. Start from the rest pose
//     with accumulated weight W = 0; for each layer with w_k > 0: W' = W + w_k,
//     u = w_k / W', then T = lerp(T, T_k, u), S = lerp(S, S_k, u), R = slerp(R, R_k, u)
//     (slerp() on the shortest arc: the quaternions are aligned to R's hemisphere first).
//     The first layer to reach a joint (W = 0, u = 1) is copied exactly. For translation
//     and scale this is the normalised weighted sum sum(w_k x_k) / sum(w_k); for rotation
//     it is slerp's weighted mean taken one layer at a time, so that two layers of weights
//     (1 - f, f) give exactly mix(a, b, f), BlendJob's crossfade (to float rounding of
//     (1 - f) + f: 1e-6), and any number of layers give a unit quaternion on a continuous
//     path as the weights move. With three or more layers reaching a joint the rotation
//     depends on their order (ozz's BlendingJob takes a normalised sum of the quaternions
//     instead, which is order-free but is not slerp for two).
//  2. The rest-pose fill (ozz's BlendingJob): when W < threshold the rest pose joins as a
//     last layer of weight threshold - W. A joint no layer reaches (W = 0) is the rest pose
//     exactly; a joint reached with W >= threshold is not changed by it.
//  3. Additive layers, in order, each applied on the result of the steps before:
//     dT = T_k - T_ref, dR = conj(R_ref) R_k (negated if its w < 0: shortest arc),
//     dS = S_k / S_ref; then T += w_k dT, R = R * nlerp(identity, dR, w_k),
//     S *= lerp(1, dS, w_k). At w_k = 0 the pose is unchanged; at w_k = 1 a pose equal to
//     the reference gives dR = identity to float rounding (1e-7), so the same pose.
//     Reference scales must not be zero.
// A layer of weight 0 is skipped (the systems do not sample it either); four joints whose
// w_k are all 0 skip that layer. Four joints per SSE2 operation (simd4.hpp).
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ossa/assets/model_asset.hpp"
#include "ossa/core/math.hpp"
#include "ossa/core/result.hpp"

namespace ossa::anim {

/// One override layer's sampled pose and weight.
struct OverrideLayer {
  std::span<const Trs> pose;   ///< the layer's local pose, one per joint
  float weight = 1.0f;         ///< in [0, 1]; 0 = skipped
  std::span<const float> mask; ///< per joint in [0, 1]; empty = every joint at 1
};

/// One additive layer: its pose and the reference pose its delta is taken from.
struct AdditiveLayer {
  std::span<const Trs> pose;       ///< the layer's local pose
  std::span<const Trs> reference;  ///< the reference pose (e.g. the clip's first key), same size
  float weight = 1.0f;             ///< in [0, 1]; 0 = skipped
  std::span<const float> mask;     ///< as OverrideLayer::mask
};

struct LayerBlendJob {
  std::span<const OverrideLayer> overrides;  ///< blended first (step 1), bottom to top
  std::span<const AdditiveLayer> additives;  ///< applied after (step 3), bottom to top
  std::span<const Trs> rest;                 ///< rest pose, one per joint
  float threshold = 0.1f;                    ///< rest-pose fill below this accumulated weight (ozz's default)
  /// Written pose, same size. It may be the very span of one input pose (the same data),
  /// not a partial overlap: each group of four joints is read whole before it is written.
  std::span<Trs> output;

  /// Sizes agree, weights and threshold in [0, 1] (threshold > 0), masks empty or sized.
  bool validate() const;
  /// Writes `output`; returns validate() (nothing written when false). Never allocates.
  bool run() const;
};

/// A joint mask: 1 for `joint` and every joint below it, 0 elsewhere and for each joint of
/// `exclude` and everything below it. Errors (nothing returned): Errc::not_found naming the
/// first name, `joint` or an exclusion, that the skeleton does not have.
Result<std::vector<float>> buildJointMask(const SkeletonData& skeleton, std::string_view joint,
                                          std::span<const std::string> exclude = {});

}  // namespace ossa::anim
