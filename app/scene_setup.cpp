#include "scene_setup.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "app.hpp"
#include "ossa/render/skin_palette.hpp"

namespace ossa::app {

Result<RenderScene> loadRenderScene(World& world, gpu::Gpu& gpu, const RenderArgs& args, int count,
                                    std::vector<std::string>* warnings) {
  UploadOptions upload;
  // With --lod off no level past 0 is drawn, and a thumbnail of one character draws level 0
  // only: none is built. Frames wait for the chain and every clip's errors (deterministic).
  upload.lod = args.load.lodOn() && args.thumbnail.empty();
  upload.lod_cache = lodCacheOptions(args.load);
  auto model = loadResources(args.model, args.load.clip_files, &gpu, warnings, args.textures.importOptions(), upload,
                             args.load.retarget, args.load.retarget_ik == "on");
  if (!model) return makeError(model.error().code, describe(model.error()));
  auto clip = pickClip(**model, args.clip);
  if (!clip) return makeError(Errc::not_found, args.model + ": " + clip.error().message);
  RenderScene scene{*model, *clip, spawnGrid(world, {*model}, {*clip}, count)};
  SkinningMethod method = SkinningMethod::linear;
  parseSkinningMethod(args.skinning, method);  // CLI11 checked the spelling
  setSkinningMethod(world, method);
  return scene;
}

SpawnedGrid spawnGrid(World& world, const std::vector<std::shared_ptr<const ModelResources>>& models,
                      const std::vector<std::shared_ptr<const AnimationClip>>& clips, int count) {
  SpawnedGrid g;
  float spacing = 0.0f;
  for (const auto& m : models) {
    const vec3 e = m->bind_bounds.empty() ? vec3(1.0f) : m->bind_bounds.extent();
    spacing = std::max(spacing, std::max(e.x, e.z) * 1.3f + 0.1f * std::max(e.y, 0.1f));
  }
  Aabb rest;
  for (const auto& m : models)
    if (const Aabb b = restPoseBounds(m); !b.empty()) rest.add(b.min), rest.add(b.max);
  g.ground = placeGround(rest);
  const int total = count * static_cast<int>(models.size());
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(total))));
  int k = 0;
  for (std::size_t mi = 0; mi < models.size(); ++mi) {
    for (int i = 0; i < count; ++i, ++k) {
      const int row = k / side, col = k % side;
      Trs t;
      t.translation = vec3((float(col) - float(side - 1) * 0.5f) * spacing, 0.0f,
                           (float(row) - float(side - 1) * 0.5f) * spacing);
      const auto& clip = clips[mi];
      Entity e = spawnCharacter(world, models[mi], t, clip);
      if (clip && clip->duration() > 0.0f) {
        AnimationPlayer& p = world.get<AnimationPlayer>(e);
        p.time = clip->start() + std::fmod(float(i) * 0.37f, clip->duration());
      }
      g.roots.push_back(e);
      if (!models[mi]->bind_bounds.empty()) {
        g.bounds.add(models[mi]->bind_bounds.min + t.translation);
        g.bounds.add(models[mi]->bind_bounds.max + t.translation);
      }
    }
  }
  return g;
}

void applyGroundPlacement(const SpawnedGrid& grid, const AnimArgs& anim, RenderSettings& settings) {
  if (!anim.groundPlane()) settings.ground_height = grid.ground.height;
}

std::string groundWhere(const GroundPlacement& ground) {
  if (ground.on_origin) return "on the origin";
  char text[64];
  std::snprintf(text, sizeof text, "under the model (y = %.3g)", ground.height);
  return text;
}

Result<Orbit> parseCamera(const std::string& text, const Aabb& bounds) {
  Orbit o = Orbit::framing(bounds);
  if (text.empty()) return o;
  std::stringstream ss(text);
  float yaw = 0, pitch = 0, dist = 0;
  char c1 = 0, c2 = 0;
  if (!(ss >> yaw >> c1 >> pitch >> c2 >> dist) || c1 != ',' || c2 != ',' || !ss.eof() || !std::isfinite(yaw) ||
      !std::isfinite(pitch) || !std::isfinite(dist) || dist <= 0.0f)
    return makeError(Errc::invalid_argument,
                     "--camera must be 'yaw,pitch,distance' (degrees, degrees, metres > 0), got '" + text + "'");
  o.yaw = glm::radians(yaw);
  o.pitch = glm::radians(pitch);
  o.distance = dist;
  return o;
}

}  // namespace ossa::app
