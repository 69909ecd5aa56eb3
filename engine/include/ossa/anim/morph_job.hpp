#pragma once
// MorphJob: CPU morph targets (blend shapes), the reference for the GPU path
// (shaders/morph.glsl). Runs before the SkinningJob, on the bind-pose mesh:
//   p' = p + sum_t w[channel_t] * dp_t      n' = n + sum_t w[channel_t] * dn_t
// over the targets whose weight is not zero (the sum in target order; the
// normal is renormalised by the skinning that follows). Weights outside
// [0, 1] extrapolate.
#include <span>

#include "ossa/assets/model_asset.hpp"
#include "ossa/core/math.hpp"

namespace ossa::anim {

struct MorphJob {
  std::span<const MorphTarget> targets;  ///< MeshData::morph_targets
  std::span<const float> weights;        ///< per morph channel (MorphWeights::weights)
  std::span<const vec3> positions;       ///< base positions (MeshData::positions)
  std::span<const vec3> normals;         ///< empty, or same size as positions
  std::span<vec3> out_positions;         ///< same size as positions (may not alias them)
  std::span<vec3> out_normals;           ///< same size as normals

  /// Sizes agree, every target's channel is inside `weights` and its vertices inside the mesh.
  bool validate() const;
  /// Writes the outputs; returns validate(). Never allocates.
  bool run() const;

  /// A job over one mesh's base and targets; the caller sets the weights and outputs.
  static MorphJob forMesh(const MeshData& mesh);
};

}  // namespace ossa::anim
