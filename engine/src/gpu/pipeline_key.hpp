#pragma once
// PipelineKey: everything that tells one graphics pipeline from another except
// the render pass it draws into — what feeds the vertex stage, how it skins,
// culls and blends, whether it only writes depth or samples the shadow map, the
// program, and the render pass's sample count. It packs into 32 bits (the hash);
// the pipeline cache keys its map by (PipelineKey, VkRenderPass). A new skinning
// method or alpha mode is a new value of its field, not a new enum row.
// No Vulkan here: tests use it directly.
#include <cstdint>
#include <string>

#include "ossa/gpu/gpu.hpp"

namespace ossa::gpu {

/// What the vertex stage reads.
enum class VertexSource : std::uint8_t {
  statics,  ///< static.vert: the Vertex format without joints and weights
  skinned,  ///< skinned.vert: the whole Vertex format
  lines,    ///< line.vert: LineVertex
  none,     ///< no vertex buffer (the shader makes its own vertices)
};

/// The shaders a pipeline runs: the cache's two mesh programs, then the programs passes add
/// with their own shaders (PipelineCache::addProgram: ground, background, lines, ...).
enum class Program : std::uint8_t {
  lit,         ///< skinned.vert or static.vert + lit.frag; depth-only: no fragment stage, or shadow_cutout.frag
  write_back,  ///< skinned.vert with WRITE_BACK: points, rasterizer discard (needs vertexStores)
  lit_lod,     ///< lit with lit.frag's LOD_SHADING (the shading level of detail); depth-only: lit
  added,       ///< the first added program; kMaxPrograms in all
};
inline constexpr int kMaxPrograms = 16;

enum class CullMode : std::uint8_t { back, none };

struct PipelineKey {
  VertexSource vertex = VertexSource::statics;
  PaletteLayout skinning = PaletteLayout::matrices;  ///< skinned.vert's SKINNING (skinned vertices only)
  CullMode cull = CullMode::back;
  AlphaMode alpha = AlphaMode::opaque;  ///< blend: blending on, depth write off; depth-only mask/blend: cutout
  bool depth_only = false;              ///< no colour attachment, depth bias (the shadow map)
  bool receive_shadows = false;         ///< lit.frag's RECEIVE_SHADOWS
  Program program = Program::lit;
  std::uint8_t samples = 1;  ///< the render pass's samples per pixel (1, 2, 4, 8, ...)

  /// The fields as bits: vertex 2, skinning 2, cull 1, alpha 2, depth_only 1, receive_shadows 1,
  /// program 4, log2(samples) 3; 16 bits in all.
  std::uint32_t pack() const;
  static PipelineKey unpack(std::uint32_t bits);
  /// The key with the fields that cannot change its pipeline set to their defaults, so that keys
  /// which build the same pipeline are one key (a static mesh's skinning method, mask against
  /// opaque in a colour pass — lit.frag reads the draw's mode —, an added program's cull mode).
  PipelineKey normalized() const;
  /// For debug names: ".lit.skinned.dq.two_sided.blend.shadowed.x4" and so on.
  std::string name() const;

  friend bool operator==(const PipelineKey& a, const PipelineKey& b) { return a.pack() == b.pack(); }
};

/// The key of a lit mesh draw, before its PipelineSet completes it (PipelineSet::complete: the
/// pass's depth-only flag and samples, then normalized()).
PipelineKey meshKey(bool skinned, PaletteLayout layout, bool cull, AlphaMode alpha, bool receive_shadows);
/// lit or lit_lod: the mesh programs, which differ in the colour passes only.
inline bool isMeshProgram(Program p) { return p == Program::lit || p == Program::lit_lod; }

/// The key of an added program (PipelineCache::addProgram) reading `vertex`.
PipelineKey programKey(Program program, VertexSource vertex);

}  // namespace ossa::gpu
