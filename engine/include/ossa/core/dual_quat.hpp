#pragma once
// Unit dual quaternions for rigid transforms (dual-quaternion skinning).
// q = real + eps * dual; a rigid transform x -> R x + t is
//   real = the rotation's unit quaternion r,   dual = 0.5 * (0, t) * r.
// Stored as two vec4, xyz = vector part, w = scalar part (the GPU layout:
// 2 x vec4 per joint, docs/rendering.md); not glm::quat, whose memory order
// depends on GLM's configuration.
#include "ossa/core/math.hpp"

namespace ossa {

struct DualQuat {
  vec4 real{0.0f, 0.0f, 0.0f, 1.0f};  ///< rotation, unit (identity by default)
  vec4 dual{0.0f};                    ///< 0.5 * (0, t) * real (zero translation by default)
};
static_assert(sizeof(DualQuat) == 32, "two vec4, the GPU layout");

/// The dual quaternion of a rigid matrix (rotation + translation; the 3x3 part
/// must be a proper rotation, it is not checked here).
DualQuat dualQuatFromRigid(const mat4& rigid);
/// The rigid matrix of a unit dual quaternion.
mat4 rigidFromDualQuat(const DualQuat& q);
/// a * b: the transform b, then a.
DualQuat operator*(const DualQuat& a, const DualQuat& b);
/// R p + t of a unit dual quaternion (for the translation alone, p = 0).
vec3 transformPoint(const DualQuat& q, const vec3& p);
/// R v of a unit dual quaternion's rotation.
vec3 rotateVector(const vec4& real, const vec3& v);

/// Splits an affine matrix into a rotation with its translation and a 3x3
/// scale/shear rest: m = [rot | m's translation] * [rest | 0], rot from the
/// columns by Gram-Schmidt keeping the Y axis (the bone axis of Blender's
/// orthogonalize_m4(m, 1)). False when the Y or X column is (near) zero or
/// not finite: no rotation can be read from it.
bool splitRotation(const mat4& m, mat4& rot);

/// The 3x3 part is a proper rotation: unit, orthogonal columns (within 1e-5
/// in squared length and dot product) and a positive determinant.
bool isRigid(const mat4& m);

}  // namespace ossa
