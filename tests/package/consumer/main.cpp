// Imports a model through the installed package and prints what it read.
#include <cstdio>

#include "ossa/assets/importer.hpp"
#include "ossa/collada/collada_importer.hpp"
#include "ossa/render/model_resources.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  ossa::ImporterRegistry registry;
  registry.add(ossa::makeColladaImporter());
  auto asset = registry.import(argv[1]);
  if (!asset) {
    std::fprintf(stderr, "%s\n", asset.error().str().c_str());
    return 1;
  }
  const std::size_t meshes = asset->meshes.size(), clips = asset->clips.size();
  auto model = ossa::createModelResourcesCpu(std::move(*asset));
  if (!model) return 1;
  std::printf("consumer: %zu meshes, %zu clips, %zu nodes\n", meshes, clips, (*model)->skeleton->size());
  return meshes > 0 && clips > 0 ? 0 : 1;
}
