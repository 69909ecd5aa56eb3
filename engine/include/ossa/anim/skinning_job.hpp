#pragma once
// SkinningJob: CPU linear-blend skinning, the reference for shaders/skinned.vert
// (same math, same order of operations as shaders/skinning.glsl):
//   M  = w_0 P[j_0] + w_1 P[j_1] + w_2 P[j_2] + w_3 P[j_3]
//   p' = (M * vec4(p, 1)).xyz
//   n' = normalize((M * vec4(n, 0)).xyz)        ((0, 1, 0) when that is zero)
// over all kMaxInfluences slots (a zero weight contributes zero). Weights are
// used as given (importers make them sum to 1; the shader renormalizes, which
// then changes nothing). Normals use the palette matrix itself, exact for
// rotations and uniform scale.
#include <span>

#include "ossa/anim/skinning_spans.hpp"
#include "ossa/assets/model_asset.hpp"
#include "ossa/core/math.hpp"

namespace ossa::anim {

/// The vertex streams come from SkinningSpans (aggregate order: the spans, then the palette).
struct SkinningJob : SkinningSpans {
  std::span<const mat4> palette;        ///< PaletteJob output

  /// Sizes agree and every joint index is inside the palette.
  bool validate() const;
  /// Writes the outputs; returns validate(). Never allocates.
  bool run() const;

  /// A job over one mesh's bind pose and skin streams; the caller sets the palette and outputs.
  static SkinningJob forMesh(const MeshData& mesh);
};

}  // namespace ossa::anim
