#pragma once
// A unit sphere at the origin with analytic normals, counter-clockwise outside: the
// shading tests' surface (every normal direction, in a known place on screen).
#include <cmath>
#include <cstdint>
#include <numbers>

#include "ossa/assets/model_asset.hpp"

namespace ossa::test {

inline MeshData uvSphere(int rings, int segments) {
  constexpr float kPiF = std::numbers::pi_v<float>;
  MeshData m;
  m.name = "sphere";
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s <= segments; ++s) {
      const float th = kPiF * float(r) / float(rings), ph = 2.0f * kPiF * float(s) / float(segments);
      const vec3 p(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
      m.positions.push_back(p);
      m.normals.push_back(p);
    }
  const auto row = std::uint32_t(segments + 1);
  for (std::uint32_t r = 0; r < std::uint32_t(rings); ++r)
    for (std::uint32_t s = 0; s < std::uint32_t(segments); ++s) {
      const std::uint32_t a = r * row + s, b = a + row;
      for (std::uint32_t i : {a, a + 1, b, a + 1, b + 1, b}) m.indices.push_back(i);  // counter-clockwise outside
    }
  return m;
}

}  // namespace ossa::test
