// A crowd of the sample character, each with its own clip and time, rendered
// offscreen to a PNG through the C++ API (no CLI). Usage: crowd MODEL OUT.png
#include <cstdio>

#include "ossa/anim/systems.hpp"
#include "ossa/assets/image_io.hpp"
#include "ossa/collada/collada_importer.hpp"
#include "ossa/gpu/gpu.hpp"
#include "ossa/render/camera.hpp"
#include "ossa/render/model_resources.hpp"
#include "ossa/render/scene_renderer.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: crowd MODEL OUT.png\n");
    return 2;
  }
  // 1. Import: the app chooses its plugins.
  ossa::ImporterRegistry importers;
  importers.add(ossa::makeColladaImporter());
  auto asset = importers.import(argv[1]);
  if (!asset) return std::fprintf(stderr, "%s\n", asset.error().str().c_str()), 1;

  // 2. A GPU (headless) and the model's GPU resources.
  auto gpu = ossa::gpu::Gpu::create();
  if (!gpu) return std::fprintf(stderr, "%s\n", gpu.error().str().c_str()), 1;
  auto model = ossa::createModelResources(**gpu, std::move(*asset));
  if (!model) return std::fprintf(stderr, "%s\n", model.error().str().c_str()), 1;

  // 3. A world with six characters, each playing its own clip at its own speed.
  ossa::World world;
  for (int i = 0; i < 6; ++i) {
    ossa::Trs place;
    place.translation = {(float(i % 3) - 1.0f) * 1.2f, 0.0f, float(i / 3) * -1.5f};
    auto clip = (*model)->clips[std::size_t(i) % (*model)->clips.size()];
    ossa::Entity e = ossa::spawnCharacter(world, *model, place, clip);
    auto& player = world.get<ossa::AnimationPlayer>(e);
    player.speed = 0.8f + 0.1f * float(i);
  }

  // 4. Advance half a second, then cross-fade everyone into the first clip.
  for (int f = 0; f < 15; ++f) ossa::updateScene(world, 1.0f / 30.0f);
  for (auto [e, player] : world.view<ossa::AnimationPlayer>()) ossa::play(player, (*model)->clips.front(), 0.25f);
  ossa::updateScene(world, 0.1f);

  // 5. Render offscreen and write the frame.
  ossa::Orbit orbit = ossa::Orbit::framing(ossa::posedBounds(world), 0.8f, 0.4f, 0.3f);
  ossa::SceneRenderer renderer;
  ossa::gpu::ImageRgba8 image;
  if (auto st = renderer.renderOffscreen(**gpu, world, orbit.camera(), 640, 360, &image); !st)
    return std::fprintf(stderr, "%s\n", st.error().str().c_str()), 1;
  if (auto st = ossa::writePng(argv[2], image.width, image.height, image.pixels); !st)
    return std::fprintf(stderr, "%s\n", st.error().str().c_str()), 1;
  int levels = 0;  // levels of detail in use: characters at one level share one instanced draw
  for (std::uint32_t n : renderer.crowdStats().per_level) levels += n > 0;
  std::printf("%zu draws for %d levels of detail, %zu palette matrices -> %s\n", renderer.drawCount(), levels,
              renderer.paletteCount(), argv[2]);
  return 0;
}
