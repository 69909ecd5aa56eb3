#pragma once
// GPU-shared data layouts, defined once. The shaders (shaders/*.glsl) declare
// the same structs; the static_asserts pin the byte layout the shaders expect.
#include <cstddef>
#include <cstdint>

#include "ossa/core/math.hpp"

namespace ossa::gpu {

/// One vertex of every mesh (skinned and static), interleaved, 52 bytes.
/// Joint indices are uint16 (a palette of up to 65535 joints); weights are
/// unorm16: quantization error <= 1/131070 per weight (7.6e-6), and the
/// shader renormalizes, so the skinned position error is below 1e-5 of the
/// model's size. See docs/rendering.md.
struct Vertex {
  float position[3];         ///< location 0, bind pose, mesh space
  float normal[3];           ///< location 1, unit
  float uv[2];               ///< location 2, v down
  std::uint8_t color[4];     ///< location 3, unorm8 RGBA vertex colour (white when absent)
  std::uint16_t joints[4];   ///< location 4, uvec4: skin joint indices into the draw's palette
  std::uint16_t weights[4];  ///< location 5, unorm16 weights, sum ~= 1
};
static_assert(sizeof(Vertex) == 52);
static_assert(offsetof(Vertex, normal) == 12);
static_assert(offsetof(Vertex, uv) == 24);
static_assert(offsetof(Vertex, color) == 32);
static_assert(offsetof(Vertex, joints) == 36);
static_assert(offsetof(Vertex, weights) == 44);

/// Irradiance spherical-harmonic coefficients (bands 0-2): the environment's diffuse light.
inline constexpr int kShCoefficients = 9;

/// Per-frame data (set 0, binding 2, a uniform buffer per frame in flight, std140):
/// what every draw of the frame shares. Written once per frame by the recorder.
struct FrameUniforms {
  mat4 view_proj;               ///< offset 0: camera, Vulkan clip space
  mat4 shadow_view_proj;        ///< offset 64: key light's clip space (the shadow pass); identity when off
  vec4 light_dir_env;           ///< offset 128: xyz = direction the light travels (world), w = environment intensity
  vec4 shadow_params;           ///< offset 144: x = 1 when shadows are on, y = depth bias, z = shadow-map texel size
  vec4 ground;                  ///< offset 160: xyz = centre of the ground square, w = half its side (0: none)
  vec4 ground_color;            ///< offset 176
  vec4 eye;                     ///< offset 192: xyz = camera position (world); w = last level of the specular map
  vec4 ground_normal;           ///< offset 208: xyz = unit normal of the ground plane (which passes through `ground`.xyz)
  vec4 light_color;             ///< offset 224: rgb = the key light's illuminance (linear), w unused
  vec4 output_params;           ///< offset 240: x = exposure scale 2^EV, y = tone mapper (Tonemap), z = 1: environment background
  vec4 irradiance_sh[kShCoefficients];  ///< offset 256: rgb = SH9 of the environment's irradiance / pi (diffuse radiance)
  mat4 inv_view_proj;           ///< offset 400: clip space to world (the background pass's view rays)
};
static_assert(sizeof(FrameUniforms) == 464);
static_assert(offsetof(FrameUniforms, eye) == 192);
static_assert(offsetof(FrameUniforms, light_dir_env) == 128);
static_assert(offsetof(FrameUniforms, irradiance_sh) == 256);
static_assert(offsetof(FrameUniforms, inv_view_proj) == 400);

/// Per-draw data (set 0, binding 3, a storage buffer per frame in flight, std430):
/// one entry per DrawItem, indexed by DrawConstants::draw_index.
struct DrawData {
  vec4 base_color;              ///< offset 0: material colour
  std::uint32_t palette_offset; ///< offset 16: first mat4 of this draw's palette in the joint buffer
  std::uint32_t joint_count;    ///< offset 20: palette stride per instance
  std::uint32_t output_offset;  ///< offset 24: write-back: first vec4 in the output buffer
  std::uint32_t textured;       ///< offset 28: 1 = sample the texture
  vec4 f0_roughness;            ///< offset 32: rgb = dielectric F0, w = perceptual roughness
  vec4 emission_cutoff;         ///< offset 48: rgb = linear emission, w = alpha cutoff (mask)
  std::uint32_t alpha_mode;     ///< offset 64: 0 opaque, 1 mask (cutout), 2 blend (AlphaMode)
  std::uint32_t unlit;          ///< offset 68: 1 = constant model, no lighting
  std::uint32_t emission_textured;  ///< offset 72: 1 = multiply the emission by the emission texture (set 3)
  float metallic;               ///< offset 76: in [0, 1]
};
static_assert(sizeof(DrawData) == 80);
static_assert(offsetof(DrawData, f0_roughness) == 32);
static_assert(offsetof(DrawData, alpha_mode) == 64);
static_assert(offsetof(DrawData, palette_offset) == 16);
static_assert(offsetof(DrawData, metallic) == 76);

/// Push constants of every pipeline: only the index of the draw's DrawData.
/// 4 of the 128 guaranteed bytes; everything else lives in the frame's buffers.
struct DrawConstants {
  std::uint32_t draw_index;     ///< offset 0: into the frame's DrawData array
};
static_assert(sizeof(DrawConstants) == 4);

/// The joint palette storage buffer is a std430 array of column-major mat4:
/// 64 bytes each, no padding, matching glm::mat4.
static_assert(sizeof(mat4) == 64);

}  // namespace ossa::gpu
