// A character walks with root motion while a masked upper-body layer waves, stepped for
// 2.25 s through the C++ API (no GPU). Usage: walk_and_wave MODEL WALK WAVE UPPER_BODY_JOINT
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ossa/anim/layers.hpp"
#include "ossa/anim/systems.hpp"
#include "ossa/collada/collada_importer.hpp"
#include "ossa/gltf/gltf_importer.hpp"
#include "ossa/render/model_resources.hpp"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: walk_and_wave MODEL WALK WAVE UPPER_BODY_JOINT\n");
    return 2;
  }
  ossa::ImporterRegistry importers;
  importers.add(ossa::makeColladaImporter());
  importers.add(ossa::makeGltfImporter());
  auto asset = importers.import(argv[1]);
  if (!asset) return std::fprintf(stderr, "%s\n", asset.error().str().c_str()), 1;
  auto model = ossa::createModelResourcesCpu(std::move(*asset));  // CPU only: no GPU needed
  if (!model) return std::fprintf(stderr, "%s\n", model.error().str().c_str()), 1;
  auto walk = (*model)->findClip(argv[2]), wave = (*model)->findClip(argv[3]);
  if (!walk || !wave) return std::fprintf(stderr, "no clip named %s or %s\n", argv[2], argv[3]), 1;

  // The character walks: root motion moves its Transform by the hips' travel.
  ossa::World world;
  ossa::Entity e = ossa::spawnCharacter(world, *model, ossa::Trs{}, walk);
  world.add<ossa::RootMotion>(e);
  // The wave plays on the upper body only: a layer masked to a joint and its subtree.
  auto mask = ossa::anim::buildJointMask(*(*model)->skeleton, argv[4]);
  if (!mask) return std::fprintf(stderr, "%s\n", mask.error().str().c_str()), 1;
  auto& layers = world.add<ossa::AnimationLayers>(e);
  ossa::addLayer(layers, wave, 1.0f).mask = std::move(*mask);

  for (int frame = 0; frame < 135; ++frame) ossa::updateScene(world, 1.0f / 60.0f);  // 2.25 s
  const ossa::vec3 at = world.get<ossa::Transform>(e).translation;
  std::printf("after 2.25 s the character stands at %.3f %.3f %.3f\n", at.x, at.y, at.z);
  const auto joint = static_cast<std::size_t>((*model)->skeleton->find(argv[4]));
  const ossa::quat now = world.get<ossa::Skeleton>(e).local[joint].rotation, rest = (*model)->skeleton->rest[joint].rotation;
  std::printf("the wave turns %s %.1f degrees from its rest\n", argv[4],
              glm::degrees(2.0f * std::acos(std::min(1.0f, std::abs(glm::dot(now, rest))))));
  return 0;
}
