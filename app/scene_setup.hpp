#pragma once
// Placing characters on a grid and framing them, shared by `render` and `view`.
#include <string>
#include <vector>

#include "ossa/ecs/world.hpp"
#include "ossa/render/camera.hpp"
#include "ossa/render/model_resources.hpp"

namespace ossa::gpu { class Gpu; }

namespace ossa::app {

struct RenderArgs;

struct SpawnedGrid {
  std::vector<Entity> roots;
  Aabb bounds;  ///< bind-pose bounds of all characters, world space
};

/// Spawns `count` characters of each model on a square grid (spacing from the
/// largest model's footprint); character i starts at clip time start + i * 0.37 s.
SpawnedGrid spawnGrid(World& world, const std::vector<std::shared_ptr<const ModelResources>>& models,
                      const std::vector<std::shared_ptr<const AnimationClip>>& clips, int count);

/// The characters `render` draws (frames and --thumbnail alike).
struct RenderScene {
  std::shared_ptr<const ModelResources> model;
  std::shared_ptr<const AnimationClip> clip;  ///< null: the model has no clip
  SpawnedGrid grid;
};

/// Loads args.model (and args.clip_files) onto `gpu`, picks args.clip, spawns `count`
/// characters of it with spawnGrid and sets args.skinning on them. On failure the error's
/// message is the whole line for `fail` (the file and what is wrong); `world` may hold
/// nothing or the spawned characters.
Result<RenderScene> loadRenderScene(World& world, gpu::Gpu& gpu, const RenderArgs& args, int count,
                                    std::vector<std::string>* warnings = nullptr);

/// "yaw,pitch,distance" in degrees/degrees/metres -> an orbit around the bounds' centre.
Result<Orbit> parseCamera(const std::string& text, const Aabb& bounds);

}  // namespace ossa::app
