#pragma once
// DualQuatPaletteJob: the dual-quaternion palette of a skinned mesh drawn with
// SkinningMethod::dual_quaternion, from the same per-joint matrix the linear
// palette holds, P = model[joint] * inverse_bind * bind_shape (PaletteJob).
//
// Per joint (docs/animation.md, "Dual-quaternion skinning", has the formula):
// - P rigid (isRigid): output = P's dual quaternion, scale = identity.
// - otherwise Blender's "Preserve Volume" split (mat4_to_dquat): with
//   B = (inverse_bind * bind_shape)^-1 the joint's bind matrix in mesh space
//   and M = model[joint], R = rot(M) * rot(B)^-1 is the rigid part (rot() the
//   rotation and translation of splitRotation(), Y axis kept) and
//   scale = R^-1 * P the affine rest, blended linearly before the DQ.
//   P = R * scale exactly. For a rigid B this is Blender's formula.
// - fallbacks, never a NaN: P not finite -> identity (the joint holds the
//   bind pose); M or B without a rotation (a zero scale) -> identity and
//   scale = P (the joint deforms exactly as under linear blending).
#include <span>

#include "ossa/assets/model_asset.hpp"
#include "ossa/core/dual_quat.hpp"
#include "ossa/core/math.hpp"

namespace ossa::anim {

struct DualQuatPaletteJob {
  std::span<const mat4> model;    ///< model-space matrices of the skeleton (LocalToModelJob)
  const SkinData* skin = nullptr; ///< joints index `model`; required
  std::span<const mat4> palette;  ///< PaletteJob's output for the same model and skin
  std::span<DualQuat> output;     ///< size skin->joints.size(): the rigid part per joint
  std::span<mat4> scale;          ///< same size: the scale/shear part per joint (identity when rigid)
  bool* scaled = nullptr;         ///< optional: set to whether any joint has a scale part other than identity

  bool validate() const;
  /// Writes `output`, `scale` and `*scaled`; returns validate(). Never allocates.
  bool run() const;
};

}  // namespace ossa::anim
