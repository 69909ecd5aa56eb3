#pragma once
// SceneRenderer: the joint-palette system and frame submission. Each frame it
// walks the SkinnedMesh view, writes every palette of the frame (entity world
// x skeleton palette) into one array that the GPU layer copies into the
// frame's storage buffer, and emits one draw per run of characters sharing a
// mesh (instanced). Characters outside the view are culled and the rest drawn at
// the level of detail their size on screen allows (docs/rendering.md).
// Buffers are reused: no heap allocation per frame after warm-up.
#include <array>
#include <limits>
#include <span>
#include <vector>

#include "ossa/ecs/world.hpp"
#include "ossa/gpu/gpu.hpp"
#include "ossa/render/culling.hpp"
#include "ossa/scene/components.hpp"

namespace ossa {

/// How a frame is drawn. Colours are linear (the targets are sRGB; docs/rendering.md).
/// The library's defaults keep shadows and ground off; `ossa view` and `ossa render` turn them on.
struct RenderSettings {
  vec3 light_dir{-0.35f, -0.8f, -0.5f};
  vec3 light_color{3.0f};       ///< the key light's illuminance (gpu::FrameDesc::light_color)
  float environment_intensity = 1.0f;  ///< scale of the Gpu's environment light (Gpu::setEnvironment; black until set)
  bool environment_background = false;  ///< the background shows the environment (else clear_color)
  float exposure = 0.0f;        ///< EV
  gpu::Tonemap tonemap = gpu::Tonemap::none;  ///< `ossa view` and `render` use neutral
  vec4 clear_color{0.0070f, 0.0080f, 0.0116f, 1.0f};  ///< linear; sRGB (0.08, 0.09, 0.11) on screen
  bool draw_skeleton = false;  ///< lines between joints, over the mesh
  bool instancing = true;      ///< one instanced draw per mesh shared by several characters
  bool skinning = true;        ///< false: draw bind pose with the static pipeline (benchmark baseline)
  bool shadows = false;        ///< the key light casts shadows (shadow map, 3x3 PCF) on the characters and the ground
  bool ground = false;         ///< a ground square under the characters' lowest joint
  /// The ground plane passes through (0, ground_height, 0); NaN: under the characters' lowest joint.
  float ground_height = std::numeric_limits<float>::quiet_NaN();
  vec3 ground_normal{0.0f, 1.0f, 0.0f};  ///< unit, n.y > 0.5 (tiltedGroundNormal(), anim/ik.hpp, makes one from a tilt)
  vec4 ground_color{0.26f, 0.27f, 0.29f, 1.0f};  ///< linear
  bool culling = true;         ///< skip characters outside the camera's frustum (and, for the shadow pass, the light's)
  bool lod = true;             ///< draw each character at the level of detail its size on screen allows
  float lod_pixel_error = 1.2f;  ///< the simplification error a level may show, in pixels (shadow pass: shadow-map texels)
  float lod_hysteresis = 0.25f;  ///< relative band around a level's switch size (no flicker at the boundary)
  /// Characters drawn at this level of detail or coarser get the shading level of detail
  /// (gpu::FrameDesc::lod_shading_level; at 1.2 px the sample reaches level 2 below about 80 px
  /// per metre); 0: never (level 0 always keeps the full program).
  int lod_shading_level = 2;
  int viewport_height = 720;     ///< pixels of the image the frame is for (renderOffscreen sets it); LOD sizes in pixels of it
};

/// What build() did with the characters (Skeleton entities with a CharacterLod) of its last frame.
struct CrowdStats {
  std::uint32_t characters = 0;   ///< characters in the world
  std::uint32_t culled = 0;       ///< drawn by no pass
  std::uint32_t shadow_only = 0;  ///< outside the camera's view, drawn into the shadow map only
  std::array<std::uint32_t, kMaxLodLevels> per_level{};  ///< characters the camera sees, per level of detail
  std::array<std::uint32_t, kMaxLodLevels> shadow_per_level{};  ///< characters the shadow pass draws, per level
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
  const CrowdStats& crowdStats() const { return stats_; }

 private:
  struct Item {
    std::uint32_t mesh, texture;
    Entity entity;
    bool blend;   ///< Shading::alpha_mode == blend: drawn after the rest, back to front
    float depth;  ///< blend: distance of the character's root from the eye
    std::uint8_t lod, shadow_lod, visibility;
  };
  /// Per Skeleton entity (by index) this frame: the passes that draw it and its level.
  struct CharacterView {
    std::uint8_t visibility = gpu::kVisibleAll;
    std::uint8_t lod = 0;
    std::uint8_t shadow_lod = 0;  ///< the shadow pass's level, chosen by the shadow map's texel size
    Sphere bounds{};
    bool bounded = false;  ///< has a CharacterLod: culled and LOD-chosen
  };
  void viewCharacters(World& world, const mat4& view, const mat4& proj, const RenderSettings& settings);
  void shadowCull(World& world, const RenderSettings& settings);
  void shadowLevels(World& world, const RenderSettings& settings);
  void collectItems(World& world, vec3 eye);
  void emitDraws(World& world, const RenderSettings& settings);
  void emitSkeletonLines(World& world);

  std::vector<CharacterView> characters_;
  CrowdStats stats_;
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
