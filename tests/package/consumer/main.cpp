// Imports a model through the installed package and prints what it read.
#include <cstdio>
#include <cstdlib>

#include <vector>

#include "ossa/assets/image_io.hpp"
#include "ossa/assets/importer.hpp"
#include "ossa/collada/collada_importer.hpp"
#include "ossa/render/model_resources.hpp"

int main(int argc, char** argv) {
  if (argc != 3) return 2;  // MODEL OUT.png
  // The program passes the codec module's place in (the library reads no environment).
  if (const char* module = std::getenv("OSSA_IMAGE_MODULE"); module && *module) ossa::setImageCodecModule(module);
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
  // Through the installed image codec module: write a PNG and read it back.
  const std::vector<std::uint8_t> px = {10, 20, 30, 255, 40, 50, 60, 128};
  if (auto st = ossa::writePng(argv[2], 2, 1, px); !st) {
    std::fprintf(stderr, "%s\n", st.error().str().c_str());
    return 1;
  }
  auto img = ossa::loadImage(argv[2]);
  if (!img || img->rgba != px) {
    std::fprintf(stderr, "the PNG did not read back: %s\n", img ? "pixels differ" : img.error().str().c_str());
    return 1;
  }
  std::printf("consumer: %zu meshes, %zu clips, %zu nodes\n", meshes, clips, (*model)->skeleton->size());
  return meshes > 0 && clips > 0 ? 0 : 1;
}
