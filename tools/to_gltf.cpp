// ossa_to_gltf: imports a model (COLLADA) and writes it as glTF 2.0.
//
//   ossa_to_gltf IN.dae OUT.gltf|OUT.glb
//
// OUT.gltf gets its buffer in OUT.bin beside it; OUT.glb holds both. Image
// URIs are written relative to OUT's folder (the images are not copied).
// What cannot be written exactly is printed as `ossa_to_gltf: warning:` lines;
// errors are one line and exit status 1. See tools/gltf_writer.hpp.
#include <cstdio>
#include <filesystem>

#include "gltf_writer.hpp"
#include "ossa/assets/importer.hpp"
#include "ossa/collada/collada_importer.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: ossa_to_gltf IN.dae OUT.gltf|OUT.glb\n");
    return 2;
  }
  ossa::ImporterRegistry importers;
  importers.add(ossa::makeColladaImporter());
  ossa::ImportOptions options;
  options.load_images = false;
  auto asset = importers.import(argv[1], options);
  if (!asset) {
    std::fprintf(stderr, "ossa_to_gltf: error: %s\n", asset.error().str().c_str());
    return 1;
  }
  auto written = ossa::tools::writeGltf(*asset, argv[2]);
  if (!written) {
    std::fprintf(stderr, "ossa_to_gltf: error: %s\n", written.error().str().c_str());
    return 1;
  }
  for (const std::string& w : *written) std::fprintf(stderr, "ossa_to_gltf: warning: %s\n", w.c_str());
  std::printf("%s: %zu meshes, %zu nodes, %zu clips\n", argv[2], asset->meshes.size(), asset->skeleton.size(), asset->clips.size());
  return 0;
}
