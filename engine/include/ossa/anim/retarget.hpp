#pragma once
// Retargeting: a clip made for one skeleton (the source) rewritten for
// another (the target) with other proportions, rest pose and joint names.
// Baked once, when the clip is bound: the result is an ordinary ClipData keyed
// for the target, so playing it costs what playing any clip costs.
//
// Reference poses. Each skeleton's reference pose R_ref (model space) is its
// skins' bind pose where a skin names the node (the inverse of its inverse
// bind matrix), else its parent's reference times its rest_matrix
// (referencePose()). The bind pose is what the mesh was modelled in, and the
// node transforms of a file may be any frame (Soldier_act.glb's are a running
// pose; its bind pose is a T-pose).
//
// The math, per key time t, with R_x(t) the model-space rotation of node x
// (the product of the local rotations from the root down) and p_x(t) its
// model-space position:
//   source pose    the source clip sampled at t (SamplingJob), unanimated
//                  channels at the source's rest
//   delta          D_s(t) = R_s(t) · R_s,ref⁻¹            (model space)
//   target         R_j(t) = D_s(t) · R_j,ref              for a mapped joint j <- s
//   local          r_j(t) = R_parent(j)(t)⁻¹ · R_j(t),    the parent's *animated*
//                  rotation (unmapped parents at their rest local)
//   root (hips)    p_j(t) = p_j,ref + k (p_s(t) − p_s,ref),  k = h_j / h_s,
//                  h = the hips' height (model-space y) in the reference pose
//                  (k = 1 when either is below 1e-6); the local translation is
//                  p_j(t) brought into the parent's animated frame
// So a rest-pose difference (T-pose against A-pose) cancels: the source at its
// reference gives the target at its reference. Every other joint keeps the
// target's rest translation and scale, so bones keep the target's lengths.
// Unmapped joints keep their rest pose (no track). Morph weight tracks are
// dropped (their channels are another model's).
//
// Keys: the output has one rotation key per mapped joint at each time of the
// union of the source clip's key times (a translation key on the root too),
// linear (a step source is sampled at its keys and then interpolated
// linearly); the rest translation (not on the root) and scale are held at one
// key, so that the clip binds as a key grid. Rotations stay on one hemisphere
// from key to key.
// Assumes both models face the same way in model space (engine space: +Y up)
// and uniform scale along each chain (a non-uniform scale makes "model-space
// rotation" ill-defined).
#include <span>
#include <vector>

#include "ossa/anim/joint_map.hpp"
#include "ossa/assets/model_asset.hpp"
#include "ossa/core/result.hpp"

namespace ossa::anim {

/// One side of a retarget: a skeleton and its model-space reference pose.
struct RetargetSkeleton {
  const SkeletonData* skeleton = nullptr;  ///< required; must outlive the call
  std::span<const mat4> reference;         ///< per node (referencePose()); empty: the rest pose
};

/// The model-space reference pose of `skeleton`: per node the bind pose of the
/// first non-rigid skin naming it (inverse of its inverse bind matrix), else its
/// parent's reference × rest_matrix (roots: rest_matrix). `skins` may be empty:
/// then the rest pose. Skin joints outside the skeleton are ignored.
std::vector<mat4> referencePose(const SkeletonData& skeleton, std::span<const SkinData* const> skins);

/// Every skin of `meshes`, for referencePose().
std::vector<const SkinData*> skinsOf(std::span<const MeshData> meshes);

/// How retargetClip bakes.
struct RetargetOptions {
  /// Place the target's feet and hands where the source's went, scaled like the hips
  /// (p_ref + k (p_s(t) − p_s,ref)), by two-bone IK (ik.hpp) of the upper and lower leg
  /// (arm), bending the way the transferred pose bends; the foot (hand) keeps its
  /// transferred model rotation. Limbs need the target's humanoid bones (JointMap::bone),
  /// mapped, as a parent-child chain. Off: rotations only (default).
  bool ik = false;
};

/// `clip` (keyed for from.skeleton, bound by track name or node index as
/// AnimationClip::bind does) rewritten for to.skeleton as the top of this file
/// says; tracks are named by the target's node names, `node` their target index.
/// Errors: Errc::invalid_argument when `map` or a reference does not fit the
/// skeletons; what AnimationClip::bind reports for the clip on the source
/// (Errc::not_found: no track names a source joint; invalid_data). Errc::not_found
/// when the map maps nothing. Nothing is returned on failure.
Result<ClipData> retargetClip(const ClipData& clip, const RetargetSkeleton& from, const RetargetSkeleton& to,
                              const JointMap& map, const RetargetOptions& options = {});

}  // namespace ossa::anim
