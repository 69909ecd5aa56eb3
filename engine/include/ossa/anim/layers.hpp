#pragma once
// LayerBlendJob: a character's layer stack, override and additive, into one local pose;
// and the joint masks that restrict a layer to part of the skeleton.
//
// Per joint i, with w_k = weight_k * mask_k[i] (mask empty = 1):
//  1. Override layers: ozz's BlendingJob, the weighted mean normalised. W = sum(w_k) over
//     the layers with w_k > 0, T = sum(w_k T_k) / W, S = sum(w_k S_k) / W, and
//     R = normalize(sum(w_k s_k R_k)), s_k = +-1 putting R_k on the hemisphere of the mean
//     so far (q and -q are one rotation). It is computed as a running mean, layer by layer
//     (acc += (x_k - acc) w_k / W), so a joint that one layer alone reaches is that layer's
//     pose exactly, bit for bit. For two layers (1 - f, f) T and S are BlendJob's lerp and
//     R is nlerp where BlendJob slerps: the same at f = 0, 1/2 and 1, and between them within
//     0.27 degrees for rotations up to 60 degrees apart (0.92 at 90, 2.2 at 120; the
//     angle of nlerp against slerp's, at its worst f). A normalised sum costs a fraction
//     of a slerp per layer and, unlike slerps taken layer by layer, does not depend on the
//     order of the layers (but for float rounding).
//  2. The rest-pose fill (ozz's BlendingJob): when W < threshold the rest pose joins as a
//     last layer of weight threshold - W. A joint no layer reaches (W = 0) is the rest pose
//     exactly; a joint reached with W >= threshold is not changed by it.
//  3. Additive layers, in order, each applied on the result of the steps before:
//     dT = T_k - T_ref, dR = conj(R_ref) R_k (negated if its w < 0: shortest arc),
//     dS = S_k / S_ref; then T += w_k dT, R = R * nlerp(identity, dR, w_k),
//     S *= lerp(1, dS, w_k). At w_k = 0 the pose is unchanged; at w_k = 1 a pose equal to
//     the reference gives dR = identity to float rounding (1e-7), so the same pose.
//     Reference scales must not be zero.
// A layer's pose is a span, or its clip at a time (LayerClip): the blend then samples the
// clip four joints at a time straight into its accumulator, the same floats as
// SamplingJob writes (so the same result bit for bit), no pose written and read back.
// A layer's pose (and an additive reference, and the rest) may also be given in groups of
// four joints (SoaTrs, soa_pose.hpp): each component one load, no transposes; the output
// may be written so too. The same floats either way, so the same result bit for bit.
// A layer of weight 0 is skipped (the systems do not sample it either); four joints whose
// w_k are all 0 skip that layer. Four joints per SSE2 operation (simd4.hpp); the running
// mean's w_k / W and the normalisations of R use the SSE estimates refined by one Newton
// step (relative error about 1e-7; not bit for bit the same on every CPU maker), dS a
// true division.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ossa/anim/soa_pose.hpp"
#include "ossa/assets/model_asset.hpp"
#include "ossa/core/math.hpp"
#include "ossa/core/result.hpp"

namespace ossa {
class AnimationClip;
}

namespace ossa::anim {

/// A layer's pose as its clip at a time, sampled inside the blend (SamplingJob's floats for
/// the joints the layer reaches; rest values where the clip animates nothing). It pays off
/// for a key-grid clip (no transposes to a pose and back); a clip in channels samples
/// faster into a pose first (SamplingJob), which animateSkeletons does.
struct LayerClip {
  const AnimationClip* clip = nullptr;  ///< bound to the skeleton of the job's rest; null = the layer's `pose`
  float time = 0.0f;                    ///< clip (document) time in seconds
};

/// One override layer's sampled pose and weight.
struct OverrideLayer {
  std::span<const Trs> pose;   ///< the layer's local pose, one per joint (unused when `sampled.clip` is set)
  float weight = 1.0f;         ///< in [0, 1]; 0 = skipped
  std::span<const float> mask; ///< per joint in [0, 1]; empty = every joint at 1
  LayerClip sampled;           ///< clip set: the pose is that clip at its time, sampled in the blend
  /// The pose in groups of four joints (soa_pose.hpp), in place of `pose` when not empty:
  /// each component of four joints one load, no transposes. The same floats, the same result.
  std::span<const SoaTrs> soa_pose;
};

/// One additive layer: its pose and the reference pose its delta is taken from.
struct AdditiveLayer {
  std::span<const Trs> pose;       ///< the layer's local pose
  std::span<const Trs> reference;  ///< the reference pose (e.g. the clip's first key), same size
  float weight = 1.0f;             ///< in [0, 1]; 0 = skipped
  std::span<const float> mask;     ///< as OverrideLayer::mask
  /// Per joint 0 = its delta is the identity, skip it (a joint neither the layer's clip nor
  /// the reference's animates: both poses are the rest there); empty = every joint.
  std::span<const std::uint8_t> joints;
  LayerClip sampled;               ///< as OverrideLayer::sampled (in place of `pose`)
  std::span<const SoaTrs> soa_pose;       ///< as OverrideLayer::soa_pose
  std::span<const SoaTrs> soa_reference;  ///< in place of `reference` when not empty, as soa_pose
};

struct LayerBlendJob {
  std::span<const OverrideLayer> overrides;  ///< blended first (step 1), bottom to top
  std::span<const AdditiveLayer> additives;  ///< applied after (step 3), bottom to top
  std::span<const Trs> rest;                 ///< rest pose, one per joint
  float threshold = 0.1f;                    ///< rest-pose fill below this accumulated weight (ozz's default)
  /// Written pose, same size. It may be the very span of one input pose (the same data),
  /// not a partial overlap: each group of four joints is read whole before it is written.
  std::span<Trs> output;
  std::span<const SoaTrs> soa_rest;  ///< in place of `rest` for the fill when not empty (rest still sizes the job)
  /// The written pose in groups of four joints, besides or in place of `output` (one of the
  /// two not empty); the same floats. It may not overlap an input.
  std::span<SoaTrs> soa_output;

  /// Sizes agree (a sampled layer's clip bound to rest's joint count; SoA spans
  /// soaGroups(rest.size()) groups), weights and threshold in [0, 1] (threshold > 0), masks
  /// empty or sized, `output` or `soa_output` given.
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
