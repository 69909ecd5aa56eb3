#pragma once
// LocalToModelJob: local joint transforms -> model-space matrices.
//
// One pass in parent-before-child order (parents[i] < i), no recursion:
//   model[i] = (parents[i] < 0 ? root : model[parents[i]]) * local_i
// where local_i = toMatrix(local[i]) when animated[i] != 0 (or `animated` is
// empty), else rest_matrix[i] exactly: a joint the clip does not move keeps
// the file's matrix, shear included, which a TRS cannot hold.
// R*S is computed for four joints per SSE2 pass and each column four rows
// at a time, in the same operations as the scalar code before it: the same
// floats (tests/anim/keyed_sampling_test.cpp checks it bitwise).
#include <cstdint>
#include <span>

#include "ossa/anim/soa_pose.hpp"
#include "ossa/core/math.hpp"

namespace ossa::anim {

struct LocalToModelJob {
  std::span<const std::int32_t> parents;      ///< SkeletonData::parents, -1 = root
  std::span<const Trs> local;                 ///< local pose, same size
  std::span<const mat4> rest_matrix;          ///< SkeletonData::rest_matrix, same size
  std::span<const std::uint8_t> animated;     ///< per joint 1 = use local; empty = all animated
  mat4 root{1.0f};                            ///< parent of the roots (identity = model space)
  std::span<mat4> output;                     ///< model-space matrices, same size
  /// In place of `local` (then empty): the local pose in groups of four joints
  /// (soaGroups(parents.size())), each component one load; the same floats, so the same
  /// matrices bit for bit.
  std::span<const SoaTrs> soa_local;

  bool validate() const;
  /// Writes `output`; returns validate(). Never allocates.
  bool run() const;
};

}  // namespace ossa::anim
