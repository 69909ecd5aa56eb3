// The child process of bench_import's peak-memory figures: imports one file
// once and prints "before after", its peak resident set (VmHWM, kB) before and
// after the import. Built twice, each linking only what its importer needs
// (-Wl,--as-needed), so that neither process carries the other's libraries:
//   bench_import_child_ossa    Ossa's COLLADA importer (engine core, assets, OpenImageIO)
//   bench_import_child_assimp  Assimp (argument raw or post)
#include <sys/resource.h>

#include <cstdio>
#include <cstring>

#if defined(OSSA_CHILD_OSSA)
#include "ossa/assets/importer.hpp"
#include "ossa/collada/collada_importer.hpp"
#elif defined(OSSA_CHILD_ASSIMP)
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#endif

namespace {

/// Peak resident set of this process image in kB: VmHWM of /proc/self/status,
/// which starts afresh at execve (getrusage's ru_maxrss would carry the parent's
/// peak across fork + exec); ru_maxrss where /proc is missing.
long maxRssKb() {
  if (std::FILE* f = std::fopen("/proc/self/status", "r")) {
    char line[256];
    long kb = -1;
    while (std::fgets(line, sizeof line, f))
      if (std::sscanf(line, "VmHWM: %ld kB", &kb) == 1) break;
    std::fclose(f);
    if (kb >= 0) return kb;
  }
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;  // kilobytes on Linux
}

/// One import, keeping the result alive until it returns (the peak includes it).
bool importOnce([[maybe_unused]] const char* kind, const char* file) {
#if defined(OSSA_CHILD_OSSA)
  ossa::ImporterRegistry registry;
  registry.add(ossa::makeColladaImporter());
  auto asset = registry.import(file);
  if (!asset) {
    std::fprintf(stderr, "ossa import failed: %s\n", asset.error().str().c_str());
    return false;
  }
  return !asset->meshes.empty();
#elif defined(OSSA_CHILD_ASSIMP)
  const unsigned post = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_LimitBoneWeights;
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(file, std::strcmp(kind, "post") == 0 ? post : 0u);
  if (!scene) {
    std::fprintf(stderr, "assimp import failed: %s\n", importer.GetErrorString());
    return false;
  }
  return scene->mNumMeshes > 0;
#else
  return false;
#endif
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s KIND FILE\n", argv[0]);
    return 2;
  }
  const long before = maxRssKb();
  if (!importOnce(argv[1], argv[2])) return 1;
  std::printf("%ld %ld\n", before, maxRssKb());
  return 0;
}
