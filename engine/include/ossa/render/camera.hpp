#pragma once
// Camera matrices for Vulkan clip space (y down, depth 0..1) and an orbit
// camera model used by the viewer and the headless renderer.
#include "ossa/core/math.hpp"
#include "ossa/scene/components.hpp"

namespace ossa {

/// Right-handed look-at view matrix of a Camera.
mat4 viewMatrix(const Camera& camera);
/// Perspective projection for Vulkan: glm::perspective (zero-to-one depth) with y flipped.
mat4 projectionMatrix(const Camera& camera, float aspect);

/// An orbit around a pivot: yaw about +Y, pitch above the horizon, distance from the pivot.
struct Orbit {
  vec3 pivot{0.0f};
  float yaw = 0.6f;       ///< radians, 0 looks down -Z (camera on +Z)
  float pitch = 0.25f;    ///< radians, clamped to (-1.5, 1.5)
  float distance = 3.0f;  ///< metres, > 0

  Camera camera(float fov_y = 0.8f) const;
  /// Places the pivot at the bounds' centre and the distance so the bounds fit the view.
  static Orbit framing(const Aabb& bounds, float fov_y = 0.8f, float yaw = 0.6f, float pitch = 0.25f);
};

/// Projects a world point to pixel coordinates (x right, y down) of a width x height image.
vec2 projectToPixel(const mat4& view_proj, const vec3& p, int width, int height);

}  // namespace ossa
