#pragma once
// DualQuatSkinningJob: CPU dual-quaternion skinning, the reference for
// skinned.vert's DUAL_QUATERNION variants (same math, same order as
// shaders/skinning.glsl). Per vertex, weights w renormalized to sum 1
// ((1, 0, 0, 0) when they sum to 0), q_k = palette[j_k]:
//   s_k = sign(dot(q_k.real, q_0.real))           antipodality: the hemisphere of influence 0
//   b   = sum_k s_k w_k q_k,  b /= |b.real|        (identity when |b.real| = 0)
//   S   = sum_k w_k scale[j_k]                     only with a scale palette (else identity)
//   p'  = b (S p)                                  rotate, then translate
//   n'  = normalize(rot(b.real) (S3x3 n))          ((0, 1, 0) when that is zero)
#include <span>

#include "ossa/anim/skinning_spans.hpp"
#include "ossa/assets/model_asset.hpp"
#include "ossa/core/dual_quat.hpp"
#include "ossa/core/math.hpp"

namespace ossa::anim {

/// The vertex streams come from SkinningSpans (aggregate order: the spans, then palette, scale).
struct DualQuatSkinningJob : SkinningSpans {
  std::span<const DualQuat> palette;  ///< DualQuatPaletteJob output
  std::span<const mat4> scale;        ///< empty (rigid palette), or DualQuatPaletteJob's scale, same size as palette

  /// Sizes agree (scale too) and every joint index is inside the palette.
  bool validate() const;
  /// Writes the outputs; returns validate(). Never allocates.
  bool run() const;

  /// A job over one mesh's bind pose and skin streams; the caller sets the palette and outputs.
  static DualQuatSkinningJob forMesh(const MeshData& mesh);
};

}  // namespace ossa::anim
