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
#define OSSA_IMPORT_ONCE_OSSA 1
#elif defined(OSSA_CHILD_ASSIMP)
#define OSSA_IMPORT_ONCE_ASSIMP 1
#endif
#include "import_once.hpp"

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
bool importOnce([[maybe_unused]] const char* kind, [[maybe_unused]] const char* file) {
#if defined(OSSA_CHILD_OSSA)
  std::optional<ossa::ModelAsset> asset;
  return ossa::bench::importWithOssa(file, asset);
#elif defined(OSSA_CHILD_ASSIMP)
  Assimp::Importer importer;
  return ossa::bench::importWithAssimp(file, std::strcmp(kind, "post") == 0, importer);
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
