#pragma once
// Interpolation primitives shared by sampling and blending.
//
// slerp() is a true spherical interpolation (constant angular speed), not
// nlerp: it uses Eberly's polynomial form ("A Fast and Accurate Algorithm for
// Computing SLERP", 2011) when the quaternions are within 120 degrees (no
// acos/sin; the usual case between keys), the trigonometric form beyond; it
// differs from a double-precision slerp by < 2e-6 over the whole range.
// It takes the shortest path (negates b when dot(a, b) < 0) and returns a unit quaternion.
#include "ossa/core/math.hpp"

namespace ossa::anim {

/// Spherical interpolation from a (t = 0) to b (t = 1) on the shortest arc, normalized.
quat slerp(quat a, quat b, float t);

/// a + (b - a) * t.
inline vec3 lerp(const vec3& a, const vec3& b, float t) { return a + (b - a) * t; }

}  // namespace ossa::anim
