#include "ossa/render/culling.hpp"

#include <algorithm>

namespace ossa {

Frustum Frustum::fromViewProj(const mat4& m) {
  auto row = [&](int i) { return vec4(m[0][i], m[1][i], m[2][i], m[3][i]); };
  const vec4 x = row(0), y = row(1), z = row(2), w = row(3);
  return Frustum{{w + x, w - x, w + y, w - y, z, w - z}};
}

bool Frustum::intersects(const Sphere& s) const {
  for (const vec4& p : planes) {
    const vec3 n(p);
    if (glm::dot(n, s.center) + p.w < -s.radius * glm::length(n)) return false;
  }
  return true;
}

float maxScale(const mat4& m) {
  return std::max({glm::length(vec3(m[0])), glm::length(vec3(m[1])), glm::length(vec3(m[2]))});
}

Sphere characterBounds(const Skeleton& skeleton, const mat4& world, float margin) {
  Aabb box;
  for (const mat4& node : skeleton.model) box.add(vec3(world * node[3]));
  if (box.empty()) box.add(vec3(world[3]));
  return {box.center(), box.radius() + margin * maxScale(world)};
}

}  // namespace ossa
