#pragma once
// SceneRenderer: the joint-palette system and frame submission. Each frame it
// walks the SkinnedMesh view, writes every palette of the frame (entity world
// x skeleton palette) into one array that the GPU layer copies into the
// frame's storage buffer, and emits one draw per run of characters sharing a
// mesh (instanced). Buffers are reused: no heap allocation per frame after warm-up.
#include <span>
#include <vector>

#include "ossa/ecs/world.hpp"
#include "ossa/gpu/gpu.hpp"
#include "ossa/scene/components.hpp"

namespace ossa {

/// How a frame is drawn. Colours are linear (the targets are sRGB; docs/rendering.md).
/// The library's defaults keep shadows and ground off; `ossa view` and `ossa render` turn them on.
struct RenderSettings {
  vec3 light_dir{-0.35f, -0.8f, -0.5f};
  float ambient = 0.3f;
  vec4 clear_color{0.0070f, 0.0080f, 0.0116f, 1.0f};  ///< linear; sRGB (0.08, 0.09, 0.11) on screen
  bool draw_skeleton = false;  ///< lines between joints, over the mesh
  bool instancing = true;      ///< one instanced draw per mesh shared by several characters
  bool skinning = true;        ///< false: draw bind pose with the static pipeline (benchmark baseline)
  bool shadows = false;        ///< the key light casts shadows (shadow map, 3x3 PCF) on the characters and the ground
  bool ground = false;         ///< a ground square under the characters' lowest joint
  vec4 ground_color{0.26f, 0.27f, 0.29f, 1.0f};  ///< linear
};

class SceneRenderer {
 public:
  /// Builds the frame for `world` seen by `camera` at the given aspect. The
  /// returned FrameDesc points into this renderer's buffers, valid until the next build().
  /// Draw order: opaque and cutout draws first (instanced runs of one mesh and texture),
  /// then blended ones, one per mesh, farthest root from the camera first.
  const gpu::FrameDesc& build(World& world, const Camera& camera, float aspect, const RenderSettings& settings = {});

  /// build() then Gpu::renderOffscreen().
  Status renderOffscreen(gpu::Gpu& gpu, World& world, const Camera& camera, int width, int height,
                         gpu::ImageRgba8* out, const RenderSettings& settings = {});

  std::size_t drawCount() const { return draws_.size(); }
  std::size_t paletteCount() const { return palettes_.size(); }

  /// The key light's clip space and the ground square for `world` (what
  /// build() puts in FrameDesc when RenderSettings::shadows is on): an
  /// orthographic view along `light_dir` around every skeleton's joints and a
  /// ground square under their lowest joint.
  static void shadowSetup(World& world, vec3 light_dir, gpu::FrameDesc& frame);

 private:
  struct Item {
    std::uint32_t mesh, texture;
    Entity entity;
    bool blend;   ///< Shading::alpha_mode == blend: drawn after the rest, back to front
    float depth;  ///< blend: distance of the character's root from the eye
  };
  void collect(World& world, vec3 eye);
  void emitDraws(World& world, const RenderSettings& settings);
  void emitSkeletons(World& world);
  std::vector<Item> items_;
  std::vector<mat4> palettes_;
  std::vector<gpu::DrawItem> draws_;
  std::vector<gpu::LineVertex> lines_;
  gpu::FrameDesc frame_;
};

}  // namespace ossa
