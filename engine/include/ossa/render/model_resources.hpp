#pragma once
// ModelResources: one imported model made ready to spawn and draw — its
// meshes and textures on the GPU, its skeleton and clips bound for playback.
// Immutable and shared by every character spawned from it. Its GPU meshes and
// textures are released when the last ModelResources sharing them goes (RAII,
// gpu::GpuResources); characters still drawing them must be gone by then.
#include <memory>
#include <string_view>
#include <vector>

#include "ossa/anim/clip.hpp"
#include "ossa/assets/model_asset.hpp"
#include "ossa/ecs/world.hpp"
#include "ossa/gpu/gpu.hpp"
#include "ossa/render/lod_cache.hpp"
#include "ossa/scene/components.hpp"

namespace ossa {

class LodBuild;  // ossa/render/lod_build.hpp

struct ModelResources {
  struct Part {
    std::shared_ptr<const MeshData> mesh;  ///< CPU mesh: bind pose, skin
    MeshHandle gpu_mesh{};
    TextureHandle texture{};               ///< none when the material has no (found) image
    TextureHandle emission_texture{};      ///< none when the material has no (found) emission image
    MaterialMaps maps{};                   ///< the metallic-roughness, normal and occlusion textures; every slot's UVs
    vec4 base_color{1.0f};                 ///< linear rgb of the material; alpha = its opacity (coverage)
    Shading shading{};                     ///< specular, shininess, emission, alpha mode of the material
    int lod_levels = 1;                    ///< levels of detail of gpu_mesh (mesh_lod.hpp)
  };
  std::shared_ptr<const SkeletonData> skeleton;
  std::vector<Part> parts;
  std::vector<std::shared_ptr<const AnimationClip>> clips;
  std::vector<MorphChannel> morph_channels;  ///< the model's morph weights (MorphTarget::channel)
  Aabb bind_bounds;  ///< bind-pose bounds of every part, model space
  /// What culling and LOD need of every character of this model: the skin margin (max over
  /// parts), the error of each level (max over the parts that have it) and the level count.
  CharacterLod lod;
  /// Owns the parts' GPU meshes and textures (null for a CPU-only model); shared
  /// with the copies withClips() makes, released with the last of them.
  std::shared_ptr<gpu::GpuResources> gpu_resources;
  /// The levels of detail and their per-clip errors (null: none are built). Also CharacterLod::feed.
  std::shared_ptr<LodBuild> lod_build;
  /// The levels are being built in the background: the parts draw level 0 until adoptLod.
  bool lod_pending = false;
  /// Owns the meshes adoptLod uploaded with their levels (the level-0 meshes stay in gpu_resources).
  std::shared_ptr<gpu::GpuResources> lod_resources;

  /// The clip named `name`, or nullptr.
  std::shared_ptr<const AnimationClip> findClip(std::string_view name) const;
  /// Index of the clip named `name`, or -1.
  int clipIndex(std::string_view name) const;
  /// Index of the morph channel named `name`, or -1.
  int morphIndex(std::string_view name) const;
};

/// How createModelResources uploads a model.
struct UploadOptions {
  /// Build each mesh's levels of detail (LodBuild: buildMeshLod, then each clip's errors;
  /// seconds for a model of 100k+ vertices). Off, each mesh has level 0 only, and every
  /// character of the model draws full detail whatever RenderSettings::lod says.
  bool lod = true;
  /// Build them on a worker thread: createModelResources returns at once with level 0 only
  /// (ModelResources::lod_pending), adoptLod takes the chain when it is ready, and each
  /// clip's errors are measured when it first plays. Off, the chain and every clip's errors
  /// are made before createModelResources returns (deterministic frames).
  bool lod_in_background = false;
  /// Where the chains are kept between runs (LodCache; an empty folder: nowhere).
  LodCacheOptions lod_cache;
};

/// Uploads the meshes and textures of `asset` and binds its clips to its
/// skeleton. Takes ownership of the mesh data (moved into shared pointers).
/// Each mesh goes up with its levels of detail (buildMeshLod, mesh_lod.hpp)
/// unless `options.lod` is off, or with level 0 first when they are built in the
/// background (UploadOptions::lod_in_background, adoptLod). The asset is checked first (ModelAsset::validate,
/// as ImporterRegistry does for files): an inconsistent one is an error.
Result<std::shared_ptr<const ModelResources>> createModelResources(gpu::Gpu& gpu, ModelAsset asset,
                                                                   const UploadOptions& options = {});

/// When `model`'s levels, built in the background, are ready: uploads them, points every
/// character of `world` drawn from `model` at the new meshes and its CharacterLod at them,
/// and returns the model with them. Otherwise returns `model` as it is. A failure of the
/// build (or of the upload) is the error; `model` and `world` then stay as they were.
Result<std::shared_ptr<const ModelResources>> adoptLod(gpu::Gpu& gpu, World& world,
                                                       const std::shared_ptr<const ModelResources>& model);

/// Same without a GPU (handles stay empty): for CPU-only tools such as `ossa pose`.
/// Checks the asset the same way.
Result<std::shared_ptr<const ModelResources>> createModelResourcesCpu(ModelAsset asset);

/// Binds clips read from another file to `model`'s skeleton by joint name and
/// returns a new ModelResources with them appended (a clip matching no joint is an error).
Result<std::shared_ptr<const ModelResources>> withClips(const ModelResources& model, const std::vector<ClipData>& clips);

/// Creates a character: a root entity with Transform (at `placement`),
/// Skeleton, CharacterLod and AnimationPlayer (playing `clip`, may be null), MorphWeights
/// when the model has morph channels, plus one entity per part with only a
/// SkinnedMesh, bound to the root (SkinnedMesh::skeleton): a part is drawn with
/// its root's transform and has none of its own. Returns the root.
Entity spawnCharacter(World& world, const std::shared_ptr<const ModelResources>& model, const Trs& placement,
                      std::shared_ptr<const AnimationClip> clip);

/// World-space bounds of every SkinnedMesh as currently posed (CPU skinning of
/// the current palettes; call after updateScene). Used to frame the camera.
Aabb posedBounds(World& world);

/// The model's bounds in its rest pose (no clip playing, morph weights at their defaults),
/// model space: one character spawned in a world of its own and posed by updateScene.
Aabb restPoseBounds(const std::shared_ptr<const ModelResources>& model);

/// Where a ground plane goes under a model (RenderSettings::ground_height).
struct GroundPlacement {
  float height = 0.0f;     ///< the plane passes through (0, height, 0)
  bool on_origin = true;   ///< true: the model stands on the origin; false: the plane is under its lowest point
};

/// The ground for models whose rest-pose bounds (world space, the union over them) are `rest`:
/// y = 0 when their lowest point is within kStandingTolerance of their height of y = 0 (a
/// character standing on the origin), otherwise just under that lowest point (by 0.1 % of the
/// height), so the ground never slices a model centred on the origin. Empty bounds: y = 0.
GroundPlacement placeGround(const Aabb& rest);
inline constexpr float kStandingTolerance = 0.02f;

/// One frame of the animation pipeline: advancePlayers(dt), updateAnimGraphs(dt), animateSkeletons,
/// animateMorphs, updateTransforms, solveFootIk and solveIkGoals (anim/ik.hpp), updatePalettes.
void updateScene(World& world, float dt);

}  // namespace ossa
