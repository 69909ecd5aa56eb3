#pragma once
// Math aliases over GLM. Engine space: right-handed, +Y up, metres; column
// vectors (M * v); quaternions w-first in glm::quat's constructor.
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

namespace ossa {
using vec2 = glm::vec2;
using vec3 = glm::vec3;
using vec4 = glm::vec4;
using mat3 = glm::mat3;
using mat4 = glm::mat4;
using quat = glm::quat;
using u16vec4 = glm::u16vec4;

/// Translation/rotation/scale, the local transform of a joint or entity.
struct Trs {
  vec3 translation{0.0f};
  quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  vec3 scale{1.0f};
};

/// T * R * S as a matrix.
mat4 toMatrix(const Trs& trs);
/// Decomposes an affine matrix into TRS (shear is dropped; a negative
/// determinant is carried by a negative x scale).
Trs decompose(const mat4& m);

/// Axis-aligned bounds; empty() until something is added.
struct Aabb {
  vec3 min{1e30f};
  vec3 max{-1e30f};
  bool empty() const { return min.x > max.x; }
  void add(const vec3& p) { min = glm::min(min, p); max = glm::max(max, p); }
  vec3 center() const { return (min + max) * 0.5f; }
  vec3 extent() const { return max - min; }
  float radius() const { return glm::length(extent()) * 0.5f; }
};
}  // namespace ossa
