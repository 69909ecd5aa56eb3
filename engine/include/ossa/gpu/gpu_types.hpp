#pragma once
// GPU-shared data layouts, defined once. The shaders (shaders/*.glsl) declare
// the same structs; the static_asserts pin the byte layout the shaders expect.
#include <cstddef>
#include <cstdint>

#include "ossa/core/math.hpp"

namespace ossa::gpu {

/// How a vertex attribute is stored (the Vulkan format it is read as: pipeline_cache.cpp).
enum class VertexFormat : std::uint8_t {
  float32x2,  ///< vec2
  float32x3,  ///< vec3
  unorm8x4,   ///< vec4 in [0, 1], 8 bits each
  uint16x4,   ///< uvec4
  unorm16x4,  ///< vec4 in [0, 1], 16 bits each
  snorm16x4,  ///< vec4 in [-1, 1], 16 bits each
};

/// Bytes of one attribute stored as `f`.
constexpr std::size_t vertexFormatSize(VertexFormat f) {
  switch (f) {
    case VertexFormat::float32x2: return 8;
    case VertexFormat::float32x3: return 12;
    case VertexFormat::unorm8x4: return 4;
    case VertexFormat::uint16x4: case VertexFormat::unorm16x4: case VertexFormat::snorm16x4: return 8;
  }
  return 0;
}

/// The vertex programs that read an attribute (VertexAttributeDesc::programs).
inline constexpr std::uint8_t kSkinnedVert = 1;  ///< shaders/skinned.vert (and the shadow and write-back passes with it)
inline constexpr std::uint8_t kStaticVert = 2;   ///< shaders/static.vert
inline constexpr std::uint8_t kMeshVerts = kSkinnedVert | kStaticVert;

/// The vertex attributes, the one table the Vertex struct, the pipelines' vertex input
/// (pipeline_cache.cpp) and the upload (resource_tables.cpp, interleaveVertices) derive from:
///   X(name, shader location, VertexFormat, C component type, components, programs)
/// A new attribute is a row here, its source in the upload, and the shaders that read it.
///   position  bind pose, mesh space
///   normal    unit
///   uv        TEXCOORD_0, v down
///   color     RGBA vertex colour (white when absent)
///   joints    skin joint indices into the draw's palette (uint16: up to 65535 joints)
///   weights   skin weights, sum ~= 1: quantization error <= 1/131070 per weight (7.6e-6), and
///             the shader renormalizes, so the skinned position error is below 1e-5 of the model's size
///   uv1       TEXCOORD_1, v down (float: tiled coordinates leave [0, 1])
///   tangent   xyz unit, in the direction of increasing u; w = handedness (+1 or -1):
///             bitangent = w x cross(normal, xyz); snorm16: direction error below 2e-5 (none: (1,0,0,1))
#define OSSA_VERTEX_ATTRIBUTES(X)                                       \
  X(position, 0, float32x3, float, 3, kMeshVerts)                       \
  X(normal, 1, float32x3, float, 3, kMeshVerts)                         \
  X(uv, 2, float32x2, float, 2, kMeshVerts)                             \
  X(color, 3, unorm8x4, std::uint8_t, 4, kMeshVerts)                    \
  X(joints, 4, uint16x4, std::uint16_t, 4, kSkinnedVert)                \
  X(weights, 5, unorm16x4, std::uint16_t, 4, kSkinnedVert)              \
  X(uv1, 6, float32x2, float, 2, kMeshVerts)                            \
  X(tangent, 7, snorm16x4, std::int16_t, 4, kMeshVerts)

/// One vertex of every mesh (skinned and static), interleaved, 68 bytes: the table's rows in order.
struct Vertex {
#define OSSA_VERTEX_FIELD(name, location, format, type, n, programs) type name[n];
  OSSA_VERTEX_ATTRIBUTES(OSSA_VERTEX_FIELD)
#undef OSSA_VERTEX_FIELD
};

/// Which attribute a table row is (VertexAttributeDesc::id).
enum class VertexAttribute : std::uint8_t {
#define OSSA_VERTEX_ID(name, location, format, type, n, programs) name,
  OSSA_VERTEX_ATTRIBUTES(OSSA_VERTEX_ID)
#undef OSSA_VERTEX_ID
};

/// A row of the attribute table, as data.
struct VertexAttributeDesc {
  VertexAttribute id;
  const char* name;
  std::uint32_t location;
  VertexFormat format;
  std::uint32_t offset;   ///< in Vertex
  std::uint32_t size;     ///< sizeof the Vertex field
  std::uint8_t programs;  ///< kSkinnedVert | kStaticVert
};

inline constexpr VertexAttributeDesc kVertexAttributes[] = {
#define OSSA_VERTEX_ROW(name, location, format, type, n, programs)                                          \
  {VertexAttribute::name, #name, location, VertexFormat::format, std::uint32_t(offsetof(Vertex, name)),  \
   std::uint32_t(sizeof(type) * n), programs},
    OSSA_VERTEX_ATTRIBUTES(OSSA_VERTEX_ROW)
#undef OSSA_VERTEX_ROW
};

/// The layout the table promises: every field is as large as its format, and the fields
/// follow each other without padding.
constexpr bool vertexTableConsistent() {
  std::size_t offset = 0;
  for (const VertexAttributeDesc& a : kVertexAttributes) {
    if (a.offset != offset || a.size != vertexFormatSize(a.format)) return false;
    offset += a.size;
  }
  return offset == sizeof(Vertex);
}
static_assert(vertexTableConsistent(), "Vertex fields must match their formats' sizes, in order, unpadded");
static_assert(sizeof(Vertex) == 68);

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
  std::uint32_t maps;           ///< offset 80: bit 0 metallic-roughness, 1 normal, 2 occlusion texture (kMap*)
  std::uint32_t uv_sets;        ///< offset 84: bit i = MaterialSlot i reads TEXCOORD_1 (uv1), else TEXCOORD_0
  float normal_scale;           ///< offset 88: the normal map's x and y scale
  float occlusion_strength;     ///< offset 92: in [0, 1]
  vec4 uv_transform[2 * 5];     ///< offset 96: per MaterialSlot the rows (xyz) of KHR_texture_transform's T R S
};
static_assert(sizeof(DrawData) == 256);
static_assert(offsetof(DrawData, f0_roughness) == 32);
static_assert(offsetof(DrawData, alpha_mode) == 64);
static_assert(offsetof(DrawData, palette_offset) == 16);
static_assert(offsetof(DrawData, metallic) == 76);
static_assert(offsetof(DrawData, maps) == 80);
static_assert(offsetof(DrawData, uv_transform) == 96);
inline constexpr std::uint32_t kMapMetallicRoughness = 1u << 0;  ///< DrawData::maps
inline constexpr std::uint32_t kMapNormal = 1u << 1;
inline constexpr std::uint32_t kMapOcclusion = 1u << 2;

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
