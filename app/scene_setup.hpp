#pragma once
// Placing characters on a grid and framing them, shared by `render` and `view`.
#include <string>
#include <vector>

#include "ossa/ecs/world.hpp"
#include "ossa/render/camera.hpp"
#include "ossa/render/model_resources.hpp"
#include "ossa/render/scene_renderer.hpp"

namespace ossa::gpu { class Gpu; }

namespace ossa::app {

struct RenderArgs;
struct AnimArgs;

struct SpawnedGrid {
  std::vector<Entity> roots;
  Aabb bounds;  ///< bind-pose bounds of all characters, world space
  GroundPlacement ground;  ///< where the ground goes under the models' rest poses (placeGround)
};

/// Puts the ground plane where `grid.ground` says, unless a flag fixed it (--foot-ik,
/// --ground-tilt: applyGroundPlane). The HUD's words for where it went: ground_where.
void applyGroundPlacement(const SpawnedGrid& grid, const AnimArgs& anim, RenderSettings& settings);
/// "on the origin" (the model stands there) or "under the model (y = -0.5)" (just under its lowest point).
std::string groundWhere(const GroundPlacement& ground);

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
