#pragma once
// One import by each importer the import benchmarks compare, shared by
// bench_import (timing) and its peak-memory children (import_child.cpp). The
// includer picks the importers it links: OSSA_IMPORT_ONCE_OSSA and/or
// OSSA_IMPORT_ONCE_ASSIMP, defined before this header. Each function keeps
// its result alive in the caller's object, so a peak measured around it
// includes the imported data; a failure is a message on stderr.
#include <cstdio>
#include <filesystem>
#include <optional>

#if defined(OSSA_IMPORT_ONCE_OSSA)
#include "ossa/assets/importer.hpp"
#include "ossa/collada/collada_importer.hpp"
#if defined(OSSA_HAVE_GLTF)
#include "ossa/gltf/gltf_importer.hpp"
#endif
#endif
#if defined(OSSA_IMPORT_ONCE_ASSIMP)
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#endif

namespace ossa::bench {

#if defined(OSSA_IMPORT_ONCE_OSSA)
/// Ossa's full import (what `ossa inspect` does: COLLADA or glTF, whichever the
/// file is) into `out`; false if it fails or has no mesh.
/// `load_images` false: textures are resolved but not decoded (BM_Import_Ossa_NoImages).
inline bool importWithOssa(const std::filesystem::path& file, std::optional<ModelAsset>& out, bool load_images = true) {
  ImporterRegistry registry;
  registry.add(makeColladaImporter());
#if defined(OSSA_HAVE_GLTF)
  registry.add(makeGltfImporter());
#endif
  ImportOptions options;
  options.load_images = load_images;
  auto asset = registry.import(file, options);
  if (!asset) {
    std::fprintf(stderr, "ossa import failed: %s\n", asset.error().str().c_str());
    return false;
  }
  out = std::move(*asset);
  return !out->meshes.empty();
}
#endif

#if defined(OSSA_IMPORT_ONCE_ASSIMP)
/// The post-processing of BM_Import_Assimp_Post.
inline constexpr unsigned kAssimpPostFlags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_LimitBoneWeights;

/// Assimp's import, raw or with kAssimpPostFlags; `importer` owns the scene. False if it fails or has no mesh.
inline bool importWithAssimp(const std::filesystem::path& file, bool post, Assimp::Importer& importer) {
  const aiScene* scene = importer.ReadFile(file.string(), post ? kAssimpPostFlags : 0u);
  if (!scene) {
    std::fprintf(stderr, "assimp import failed: %s\n", importer.GetErrorString());
    return false;
  }
  return scene->mNumMeshes > 0;
}
#endif

}  // namespace ossa::bench
