#pragma once
// Blend-space weights: how much of each clip a parameter value asks for.
//
// 1-D: points a_0 < a_1 < ... < a_{n-1} on a line. For x <= a_0 the weight of
// point 0 is 1, for x >= a_{n-1} the weight of the last point is 1 (clamped
// outside the end points); between a_i <= x < a_{i+1}, with
// t = (x - a_i) / (a_{i+1} - a_i), w_i = 1 - t and w_{i+1} = t, all others 0.
// At most two weights are non-zero.
//
// 2-D: points p_k in the plane and triangles over them (Delaunay by
// Bowyer-Watson, or given). Inside a triangle (a, b, c) the weights are the
// barycentric coordinates of x: x = w_a a + w_b b + w_c c, w_a + w_b + w_c = 1,
// all >= 0, so at a point its own clip has weight 1. Outside every triangle x
// is replaced by the nearest point on the triangulation (on its hull), and the
// weights are that point's barycentric coordinates (at most two non-zero). At
// most three weights are non-zero. Distances and the Delaunay criterion are
// measured after each axis is scaled to the points' extent on it (a speed in
// m/s and a direction in [-1, 1] weigh the same), which leaves barycentric
// weights unchanged.
//
// Every function writes `weights` (one per point) and never allocates, except
// triangulate(), which runs once when a graph is built.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "ossa/core/math.hpp"

namespace ossa::anim {

/// Indices of three points of a 2-D blend space, counter-clockwise.
using BlendTriangle = std::array<std::uint32_t, 3>;

/// 1-D weights (top of this file). `points` strictly increasing, non-empty;
/// weights.size() == points.size(). A NaN x counts as the first point.
void blendWeights1D(std::span<const float> points, float x, std::span<float> weights);

/// 2-D weights (top of this file). `scale` multiplies both axes of points and
/// x before measuring (axisScale()); `triangles` non-empty, indices < points.size().
void blendWeights2D(std::span<const vec2> points, std::span<const BlendTriangle> triangles, vec2 scale, vec2 x,
                    std::span<float> weights);

/// 1 / the points' extent on each axis (1 on an axis where they do not spread).
vec2 axisScale(std::span<const vec2> points);

/// The Delaunay triangulation of `points` (Bowyer-Watson, in the scaled space of
/// axisScale()), counter-clockwise, without triangles of (near) zero area.
/// Empty when the points are fewer than 3 or all on one line; points must be distinct.
std::vector<BlendTriangle> triangulate(std::span<const vec2> points);

/// Twice the signed area of the triangle (a, b, c) after scaling by `scale`
/// (> 0 when counter-clockwise).
float signedArea2(vec2 a, vec2 b, vec2 c, vec2 scale);

}  // namespace ossa::anim
