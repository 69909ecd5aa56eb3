#pragma once
// tposeReference: a skeleton's reference pose with its humanoid limbs
// straightened into a T-pose, the common ground on which retargeting compares
// two rigs (retarget.hpp). Files bind their meshes in whatever pose they were
// modelled in: Mixamo rigs in a T-pose, the sample character with its arms
// hanging down. Rest-relative transfer keeps that difference (an arms-down
// clip on a T-pose rig plays "arms at rest", i.e. out); transferred relative
// to T-posed references both rigs agree on what "arms out" is, and a clip's
// arms go where the source's went. Unity's "Enforce T-Pose" and Unreal's
// retarget pose do the same.
//
// In engine space (+Y up, the character facing +Z, its left at +X), one pass
// parent before child over the reference matrices; a node keeps its local
// transform relative to its (straightened) parent, and each of these bones is
// turned about its own joint, by the shortest arc, so that the segment to the
// next bone points as listed:
//   leftUpperArm -> leftLowerArm -> leftHand  +X    (right: -X)
//   leftUpperLeg -> leftLowerLeg -> leftFoot  -Y    (right: the same)
// A segment whose end bone the skeleton lacks keeps its angle to its parent;
// spine, neck, head, shoulders, hands, feet and fingers are left as they are.
#include <cstdint>
#include <span>
#include <vector>

#include "ossa/assets/model_asset.hpp"
#include "ossa/core/math.hpp"

namespace ossa::anim {

/// `reference` (model space, per node of `skeleton`) with the limbs straightened as
/// above; `bones`: per node its canonical humanoid bone, -1 = none (JointMap::bone,
/// JointMap::source_bone). Sizes must match the skeleton; otherwise `reference` is
/// returned as it is.
std::vector<mat4> tposeReference(const SkeletonData& skeleton, std::span<const mat4> reference,
                                 std::span<const std::int32_t> bones);

}  // namespace ossa::anim
