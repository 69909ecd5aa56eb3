#pragma once
// The glTF 2.0 metallic-roughness BRDF (Appendix B) on the CPU, written from the spec
// for the tests that predict lit pixels (lit.frag's directLight, shaders/pbr.glsl):
// GGX D, height-correlated Smith visibility, Schlick Fresnel, Lambert diffuse, and
// the multiple-scattering compensation 1 + F0 (1 / dfg.y - 1).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "ossa/gpu/gpu.hpp"
#include "ossa/render/environment.hpp"

namespace ossa::test {

inline constexpr float kPi = std::numbers::pi_v<float>;
inline constexpr float kMinRoughness = 0.03f;  ///< shaders/pbr.glsl MIN_ROUGHNESS

/// The DFG table read as the GPU's linear, clamped sampler reads it at (n.v, roughness).
inline vec2 sampleDfg(const gpu::FloatImage& t, float ndv, float roughness) {
  const float fx = ndv * float(t.width) - 0.5f, fy = roughness * float(t.height) - 0.5f;
  const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
  const float tx = fx - float(x0), ty = fy - float(y0);
  auto at = [&](int x, int y) {
    x = std::clamp(x, 0, t.width - 1), y = std::clamp(y, 0, t.height - 1);
    const float* p = &t.rgba[(std::size_t(y) * t.width + x) * 4];
    return vec2(p[0], p[1]);
  };
  return glm::mix(glm::mix(at(x0, y0), at(x0 + 1, y0), tx), glm::mix(at(x0, y0 + 1), at(x0 + 1, y0 + 1), tx), ty);
}

/// Radiance toward unit v of a surface (base colour `base`, Shading `s`) with unit normal n,
/// lit from unit direction l (toward the light) by illuminance e. `dfg`: the DFG table the
/// Gpu was given (dfgTable(); its dfg.y drives the compensation), null: none (dfg.y = 1).
inline vec3 directLight(vec3 base, const Shading& s, vec3 n, vec3 v, vec3 l, vec3 e, const gpu::FloatImage* dfg) {
  const float ndl = glm::dot(n, l);
  if (ndl <= 0.0f) return vec3(0.0f);
  const float ndv = std::max(glm::dot(n, v), 1e-4f);
  const vec3 h = glm::normalize(l + v);
  const float ndh = std::max(glm::dot(n, h), 0.0f), vdh = std::max(glm::dot(v, h), 0.0f);
  const float r = std::clamp(s.roughness, kMinRoughness, 1.0f), a = r * r, a2 = a * a;
  const vec3 c_diff = base * (1.0f - s.metallic), f0 = glm::mix(s.f0, base, s.metallic);
  const vec3 f = f0 + (vec3(1.0f) - f0) * std::pow(1.0f - vdh, 5.0f);
  const float dd = ndh * ndh * (a2 - 1.0f) + 1.0f, d = a2 / (kPi * dd * dd);
  const float vis = 0.5f / (ndl * std::sqrt(ndv * ndv * (1.0f - a2) + a2) + ndv * std::sqrt(ndl * ndl * (1.0f - a2) + a2));
  const float dfg_y = dfg ? sampleDfg(*dfg, ndv, r).y : 1.0f;
  const vec3 energy = vec3(1.0f) + f0 * (1.0f / dfg_y - 1.0f);
  return ((vec3(1.0f) - f) * c_diff / kPi + f * (d * vis) * energy) * e * ndl;
}

/// The key light's share of frame `f` at world point p with normal n (no environment, no shadow).
inline vec3 keyLight(const gpu::FrameDesc& f, vec3 base, const Shading& s, vec3 p, vec3 n,
                     const gpu::FloatImage* dfg = nullptr) {
  const vec3 eye = vec3(glm::inverse(f.view)[3]);
  return directLight(base, s, glm::normalize(n), glm::normalize(eye - p), -glm::normalize(f.light_dir), f.light_color,
                     dfg);
}

}  // namespace ossa::test
