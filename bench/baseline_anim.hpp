#pragma once
// The baseline of the keyed-clip benchmarks: a frozen copy of Ossa's clip storage,
// SamplingJob, BlendJob (with its slerp) and LocalToModelJob as of commit
// 1a3a592, before the keyed-clip work. bench_anim times it side by side with
// today's jobs in the same run, and tests/anim/keyed_sampling_test.cpp checks
// the new sampler against it. Do not optimise this code: it is the yardstick.
#include <cstdint>
#include <span>
#include <vector>

#include "ossa/assets/model_asset.hpp"
#include "ossa/core/math.hpp"

namespace ossa::baseline {

/// AnimationClip as it was: per joint three channel ranges into contiguous
/// float times and values, plus each rotation interval's slerp plane.
struct Clip {
  struct Channel {
    std::uint32_t first = 0;
    std::uint32_t count = 0;
    float inv_step = 0.0f;
    Interpolation interpolation = Interpolation::linear;
  };
  struct Joint {
    std::int32_t node = 0;
    Channel translation, rotation, scale;
  };
  std::vector<Joint> joints;
  std::vector<std::uint8_t> animated;
  std::vector<float> t_times, r_times, s_times;
  std::vector<vec3> t_values;
  std::vector<quat> r_values, r_ortho;
  std::vector<float> r_angle;
  std::vector<vec3> s_values;

  /// Bytes of key data (times, values, slerp planes), the figure of docs/performance.md.
  std::size_t keyBytes() const;
  /// Number of keys over all channels.
  std::size_t keyCount() const { return t_times.size() + r_times.size() + s_times.size(); }
};

/// The old AnimationClip::bind, without its error reporting: tracks match
/// nodes by name (index when unnamed); the caller passes well-formed tracks.
Clip bind(const ClipData& clip, const SkeletonData& skeleton);

/// The old SamplingJob::run (rest.size() == output.size() == skeleton size).
void sample(const Clip& clip, float time, std::span<const Trs> rest, std::span<Trs> output);

/// The old BlendJob::run.
void blend(std::span<const Trs> a, std::span<const Trs> b, float weight, std::span<Trs> output);

/// The old LocalToModelJob::run (animated empty = all animated), without validate().
void localToModel(std::span<const std::int32_t> parents, std::span<const Trs> local,
                  std::span<const mat4> rest_matrix, std::span<const std::uint8_t> animated, const mat4& root,
                  std::span<mat4> output);

/// The old slerp() of interpolate.cpp.
quat slerp(quat a, quat b, float t);

}  // namespace ossa::baseline
