#pragma once
// SamplingJob: a clip's local pose at one time.
//
// Per channel: before the first key holds the first, after the last holds the
// last; between keys, linear interpolation lerps translation and scale and
// slerps rotation on the shortest arc (normalized); step holds the earlier
// key. Joints (or channels) the clip does not animate get `rest`'s value.
// Keys are found from the time (a guess from the key spacing, checked, else
// binary search), so no per-player cursor is needed and any seek is as fast as
// forward play. A key-grid clip (clip.hpp) locates its interval once for all
// joints and interpolates four joints per SIMD operation; its slerp is
// Eberly's polynomial form (the one slerp() uses), within 1e-6 rad of the
// channel path's, which uses the interval's precomputed slerp plane.
#include <cstdint>
#include <span>

#include "ossa/anim/clip.hpp"
#include "ossa/anim/soa_pose.hpp"
#include "ossa/core/math.hpp"

namespace ossa::anim {

struct SamplingJob {
  const AnimationClip* clip = nullptr;  ///< bound to the skeleton of `rest`; required
  float time = 0.0f;                    ///< clip (document) time in seconds
  std::span<const Trs> rest;            ///< rest pose, size clip->jointCount()
  std::span<Trs> output;                ///< written pose, same size (may not alias rest)
  /// Per joint 1 = write it, 0 = leave output[i] as it is; empty = every joint. A masked
  /// layer samples its mask's joints only; a key-grid group of four with none of them
  /// selected is skipped whole. The joints written get the same floats as without it.
  std::span<const std::uint8_t> joints;
  /// In place of `output` (which is then empty): the pose in groups of four joints
  /// (soaGroups(rest.size()) groups), the same floats as `output` gets, each joint at its
  /// lane (SoaTrs). Joints not written (`joints`) and the padding lanes are left as they are.
  std::span<SoaTrs> soa_output;

  /// True when the inputs are consistent: `output` sized and `soa_output` empty, or `output`
  /// empty and `soa_output` sized (run() does nothing otherwise).
  bool validate() const;
  /// Writes `output`; returns validate(). Never allocates.
  bool run() const;
};

}  // namespace ossa::anim
