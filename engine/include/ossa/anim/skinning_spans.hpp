#pragma once
// SkinningSpans: the vertex streams a CPU skinning job reads and writes, shared
// by SkinningJob (linear blend) and DualQuatSkinningJob; each adds its palette.
// The caller owns every span; a job never allocates.
#include <cstddef>
#include <span>

#include "ossa/assets/model_asset.hpp"
#include "ossa/core/math.hpp"

namespace ossa::anim {

struct SkinningSpans {
  std::span<const vec3> positions;      ///< bind-pose positions (MeshData::positions)
  std::span<const vec3> normals;        ///< empty, or same size as positions
  std::span<const u16vec4> joints;      ///< indices into the palette, same size as positions
  std::span<const vec4> weights;        ///< same size as positions
  std::span<vec3> out_positions;        ///< same size as positions
  std::span<vec3> out_normals;          ///< same size as normals (empty when normals is)

  /// Sizes agree and every joint index is below `palette_size`.
  bool validate(std::size_t palette_size) const;

  /// One mesh's bind pose and skin streams; the outputs are left empty.
  static SkinningSpans forMesh(const MeshData& mesh);
};

}  // namespace ossa::anim
