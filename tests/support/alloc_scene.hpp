#pragma once
// The scene both allocation tests draw (render/alloc_test.cpp counts operator new on the
// frame's thread, alloc/all_threads_alloc_test.cpp malloc on every thread): 16 sample
// characters with shadows, ground and the Gpu's default 4x MSAA, crossfades in flight,
// every third mesh skinned with dual quaternions (one on a scaled placement), warmed up.
#include <cmath>
#include <memory>
#include <string>

#include "ossa/anim/systems.hpp"
#include "ossa/ecs/world.hpp"
#include "ossa/render/camera.hpp"
#include "ossa/render/scene_renderer.hpp"
#include "support/model_fixture.hpp"

namespace ossa::test {

struct AllocScene {
  static constexpr int kCharacters = 16, kWidth = 320, kHeight = 180;
  std::unique_ptr<gpu::Gpu> gpu;
  std::shared_ptr<const ModelResources> model;
  World world;
  Camera camera;
  SceneRenderer renderer;
  RenderSettings look;  // what `ossa view` draws: shadows and ground
  gpu::ImageRgba8 image;

  /// Frame `i`: the animation advanced 1/60 s, then drawn, read back on even frames.
  bool frame(int i) {
    updateScene(world, 1.0f / 60.0f);
    return renderer.renderOffscreen(*gpu, world, camera, kWidth, kHeight, i % 2 ? nullptr : &image, look).ok();
  }
};

inline void spawnAllocCharacters(AllocScene& s, const std::shared_ptr<const AnimationClip>& walk,
                                 const std::shared_ptr<const AnimationClip>& idle) {
  for (int i = 0; i < AllocScene::kCharacters; ++i) {
    Trs place;
    place.translation = vec3(float(i % 4) * 0.8f, 0.0f, -float(i / 4) * 0.8f);
    Entity root = spawnCharacter(s.world, s.model, place, i % 2 ? walk : idle);
    auto& p = s.world.get<AnimationPlayer>(root);
    p.time = p.clip->start() + std::fmod(0.37f * float(i), p.clip->duration());
    if (i % 4 == 0) play(p, walk, 100.0f);  // a crossfade stays in flight the whole test
  }
  int nth = 0;
  Entity scaled{};
  for (auto [e, mesh] : s.world.view<SkinnedMesh>()) {
    (void)e;
    if (nth++ % 3 != 0) continue;
    mesh.skinning = SkinningMethod::dual_quaternion;
    scaled = mesh.skeleton;
  }
  s.world.get<Transform>(scaled).scale = vec3(1.2f);
}

/// Makes the scene and warms it up (every frame-in-flight slot, both read-back modes, the
/// PoseScratch of each entity). Without the validation layer: it allocates inside Vulkan
/// calls, and no shipped frame has it. Returns what failed, or nothing.
inline std::string makeAllocScene(AllocScene& s) {
  gpu::GpuOptions options;
  options.validation = false;
  auto created = gpu::Gpu::create(options);
  if (!created) return created.error().str();
  s.gpu = std::move(*created);
  auto asset = importFile(sampleCharacter());
  if (!asset) return asset.error().str();
  auto model = createModelResources(*s.gpu, std::move(*asset));
  if (!model) return model.error().str();
  s.model = *model;
  auto walk = s.model->findClip("walk"), idle = s.model->findClip("idle");
  if (!walk || !idle) return "the sample has no walk or idle clip";
  spawnAllocCharacters(s, walk, idle);
  updateScene(s.world, 0.0f);
  s.camera = Orbit::framing(posedBounds(s.world)).camera();
  s.look.shadows = s.look.ground = true;
  for (int i = 0; i < 4; ++i)
    if (!s.frame(i)) return "a warm-up frame failed";
  return {};
}

}  // namespace ossa::test
