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

struct RenderSettings {
  vec3 light_dir{-0.35f, -0.8f, -0.5f};
  float ambient = 0.3f;
  vec4 clear_color{0.08f, 0.09f, 0.11f, 1.0f};
  bool draw_skeleton = false;  ///< lines between joints, over the mesh
  bool instancing = true;      ///< one instanced draw per mesh shared by several characters
  bool skinning = true;        ///< false: draw bind pose with the static pipeline (benchmark baseline)
  bool shadows = false;        ///< the key light casts shadows (shadow map, 3x3 PCF) on the characters and a ground plane
};

class SceneRenderer {
 public:
  /// Builds the frame for `world` seen by `camera` at the given aspect. The
  /// returned FrameDesc points into this renderer's buffers, valid until the next build().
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
  };
  std::vector<Item> items_;
  std::vector<mat4> palettes_;
  std::vector<float> morph_weights_;  ///< per morphed instance: its MorphWeights::weights
  std::vector<gpu::DrawItem> draws_;
  std::vector<gpu::LineVertex> lines_;
  gpu::FrameDesc frame_;
  /// Appends the weights of `mesh`'s character when it is morphed; returns the stride (0: not morphed).
  std::uint32_t appendMorphs(World& world, const SkinnedMesh& mesh, bool skinning);
};

}  // namespace ossa
