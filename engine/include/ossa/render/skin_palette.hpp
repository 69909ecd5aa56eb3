#pragma once
// The GPU palette of one skinned mesh: its joints in world space, laid out for
// the skinned.vert variant of its SkinningMethod (gpu::PaletteLayout).
#include <cstdint>
#include <string>
#include <vector>

#include "ossa/anim/skinning_spans.hpp"
#include "ossa/ecs/world.hpp"
#include "ossa/gpu/gpu.hpp"
#include "ossa/scene/components.hpp"

namespace ossa {

/// Appends `mesh`'s palette with the entity placement `world` applied and
/// returns its layout; the mesh's per-instance stride is what was appended.
/// - linear: world * palette[i], one mat4 per joint.
/// - dual_quaternion, `world` rigid and no scale part: dq(world) * dq_palette[i],
///   two joints per mat4 (an odd count ends with an identity joint).
/// - dual_quaternion otherwise: per joint the scale matrix then (real, dual,
///   0, 0). With W = rot(W) * K (splitRotation; K = [K3 | 0]): a uniform
///   K3 = s I scales each dual part and scale matrix by s (exact, blending
///   included); a non-uniform K3 gives rigid' = rot(W) * R_i and scale' =
///   R_i^-1 * K * R_i * scale_i (exact per joint, blended an approximation).
/// A dual_quaternion mesh whose dq_palette is not computed yet is appended linearly.
/// Allocates only when `out` grows.
gpu::PaletteLayout appendGpuPalette(const SkinnedMesh& mesh, const mat4& world, std::vector<mat4>& out);

/// The CPU reference skinning of `spans` by `mesh`'s method: SkinningJob with its
/// palette, or DualQuatSkinningJob with its dq_palette (and dq_scale when dq_scaled).
/// False when the spans do not validate against that palette.
bool skinOnCpu(const SkinnedMesh& mesh, const anim::SkinningSpans& spans);

/// Sets `m` on every SkinnedMesh of `world` (the next updatePalettes() fills
/// the dual-quaternion palettes; linear meshes keep theirs).
void setSkinningMethod(World& world, SkinningMethod m);

/// The CLI spelling of a method: "linear" or "dual-quaternion".
const char* skinningMethodName(SkinningMethod m);
/// Parses the CLI spelling; false for anything else.
bool parseSkinningMethod(const std::string& text, SkinningMethod& out);

}  // namespace ossa
