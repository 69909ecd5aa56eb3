#pragma once
// Placing characters on a grid and framing them, shared by `render` and `view`.
#include <vector>

#include "ossa/ecs/world.hpp"
#include "ossa/render/camera.hpp"
#include "ossa/render/model_resources.hpp"

namespace ossa::app {

struct SpawnedGrid {
  std::vector<Entity> roots;
  Aabb bounds;  ///< bind-pose bounds of all characters, world space
};

/// Spawns `count` characters of each model on a square grid (spacing from the
/// largest model's footprint); character i starts at clip time start + i * 0.37 s.
SpawnedGrid spawnGrid(World& world, const std::vector<std::shared_ptr<const ModelResources>>& models,
                      const std::vector<std::shared_ptr<const AnimationClip>>& clips, int count);

/// "yaw,pitch,distance" in degrees/degrees/metres -> an orbit around the bounds' centre.
Result<Orbit> parseCamera(const std::string& text, const Aabb& bounds);

}  // namespace ossa::app
