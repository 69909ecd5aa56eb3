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

/// Push constants of the mesh pipelines (std430-like packing, 128 bytes max).
struct DrawConstants {
  mat4 view_proj;               ///< offset 0
  vec4 base_color;              ///< offset 64
  vec4 light_dir_ambient;       ///< offset 80: xyz = direction the light travels (world), w = ambient
  std::uint32_t palette_offset; ///< offset 96: first mat4 of this draw's palette in the joint buffer
  std::uint32_t joint_count;    ///< offset 100: palette stride per instance
  std::uint32_t output_offset;  ///< offset 104: write-back: first vec4 in the output buffer
  std::uint32_t textured;       ///< offset 108: 1 = sample the texture
};
static_assert(sizeof(DrawConstants) == 112);
static_assert(offsetof(DrawConstants, palette_offset) == 96);

/// The joint palette storage buffer is a std430 array of column-major mat4:
/// 64 bytes each, no padding, matching glm::mat4.
static_assert(sizeof(mat4) == 64);

}  // namespace ossa::gpu
