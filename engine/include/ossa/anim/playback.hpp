#pragma once
// Playback time: how a player's clip time moves with the wall clock.
#include <cmath>

namespace ossa::anim {

/// Returns the clip time after `dt` wall seconds at `speed` (negative plays
/// backwards) from `time`, for a clip spanning [start, end] seconds.
///  - loop: wraps over [start, end) keeping the overshoot, in either
///    direction (0.9 + 0.2 on [0, 1] gives 0.1; 0.1 - 0.2 gives 0.9); any
///    number of whole periods is skipped.
///  - no loop: clamps to [start, end].
/// A clip with end <= start always yields `start`.
inline float advanceTime(float time, float dt, float speed, bool loop, float start, float end) {
  const float duration = end - start;
  if (!(duration > 0.0f)) return start;
  float t = time + dt * speed;
  if (!loop) return t < start ? start : (t > end ? end : t);
  t = start + std::fmod(t - start, duration);  // fmod keeps the sign of its first argument
  if (t < start) t += duration;
  if (t >= end) t -= duration;                 // rounding of the line above may land on end
  return t;
}

}  // namespace ossa::anim
