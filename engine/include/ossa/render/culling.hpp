#pragma once
// Frustum culling of characters (docs/rendering.md, "Culling"): a bounding
// sphere per character from its posed skeleton, tested against the planes of a
// clip space (the camera's, or the key light's for the shadow pass).
#include "ossa/core/math.hpp"
#include "ossa/scene/components.hpp"

namespace ossa {

/// A world-space sphere.
struct Sphere {
  vec3 center{0.0f};
  float radius = 0.0f;
};

/// The six planes of a Vulkan clip space (x, y in [-w, w], z in [0, w]), pointing inwards.
struct Frustum {
  vec4 planes[6];  ///< xyz = normal (not unit), w = offset: inside when dot(xyz, p) + w >= 0

  static Frustum fromViewProj(const mat4& view_proj);
  /// False only when the sphere lies wholly outside one plane (conservative).
  bool intersects(const Sphere& s) const;
};

/// The bounds of a posed character: the box around every node of the skeleton
/// (model space, then `world`), grown by `margin` (model units, scaled with
/// `world`) to cover the skin (CharacterLod::skin_margin).
Sphere characterBounds(const Skeleton& skeleton, const mat4& world, float margin);

/// The largest scale factor of `m`'s upper 3x3 (the length of its longest column).
float maxScale(const mat4& m);

}  // namespace ossa
