#include "ossa/render/camera.hpp"

#include <algorithm>
#include <cmath>

namespace ossa {

mat4 viewMatrix(const Camera& c) { return glm::lookAtRH(c.eye, c.target, c.up); }

mat4 projectionMatrix(const Camera& c, float aspect) {
  mat4 p = glm::perspectiveRH_ZO(c.fov_y, aspect > 0.0f ? aspect : 1.0f, c.near_z, c.far_z);
  p[1][1] *= -1.0f;
  return p;
}

Camera Orbit::camera(float fov_y) const {
  Camera c;
  const float p = std::clamp(pitch, -1.5f, 1.5f);
  const float d = std::max(distance, 1e-4f);
  const vec3 dir(std::sin(yaw) * std::cos(p), std::sin(p), std::cos(yaw) * std::cos(p));
  c.eye = pivot + dir * d;
  c.target = pivot;
  c.fov_y = fov_y;
  c.near_z = std::max(d * 0.01f, 1e-4f);
  c.far_z = d * 10.0f + 10.0f;
  return c;
}

Orbit Orbit::framing(const Aabb& bounds, float fov_y, float yaw, float pitch) {
  Orbit o;
  o.yaw = yaw;
  o.pitch = pitch;
  if (bounds.empty()) return o;
  o.pivot = bounds.center();
  const float r = std::max(bounds.radius(), 1e-3f);
  o.distance = r / std::sin(fov_y * 0.5f) * 1.05f;
  return o;
}

vec2 projectToPixel(const mat4& vp, const vec3& p, int width, int height) {
  vec4 c = vp * vec4(p, 1.0f);
  vec3 ndc = vec3(c) / c.w;
  return {(ndc.x * 0.5f + 0.5f) * float(width), (ndc.y * 0.5f + 0.5f) * float(height)};
}

}  // namespace ossa
