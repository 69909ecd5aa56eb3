// Import throughput and peak memory: Ossa's COLLADA and glTF importers (the full import
// `ossa inspect` does: deduplicated, indexed, skinned, GPU-ready meshes,
// skeleton, clips, decoded textures) side by side with Assimp reading the same
// file with no post-processing (BM_Import_Assimp_Raw, which does less work) and
// with Triangulate | JoinIdenticalVertices | LimitBoneWeights (_Post).
//
// MB/s: SetBytesProcessed(file size). Peak memory: counter peak_rss_mb, the
// peak resident set (VmHWM) of a fresh child process that imports the file
// once: bench_import_child_ossa or bench_import_child_assimp (import_child.cpp),
// each linked with only its own importer's libraries; peak_rss_delta_mb
// subtracts that child's peak before the import (libraries, loader), so it is
// the import's own peak.
//
// glTF: the Khronos Fox (.glb) and large.gltf, large.dae written as
// glTF by ossa_to_gltf (same density), against Assimp's glTF2 importer raw;
// the Ossa side runs when the build has the glTF importer (OSSA_HAVE_GLTF).
// BM_Import_Ossa_NoImages is the same import with load_images = false (the
// texture resolved, not decoded), which is what Assimp's raw import does with
// an image; a .gltf's MB/s counts its .bin too.
//
// The _Post variant on the large files takes about a minute per import: it
// runs (Iterations(1)) only with OSSA_BENCH_SLOW=1, otherwise on astroBoy only.
#include <benchmark/benchmark.h>

#include "ossa/core/memory.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#define OSSA_IMPORT_ONCE_OSSA 1
#ifdef OSSA_HAVE_ASSIMP
#define OSSA_IMPORT_ONCE_ASSIMP 1
#endif
#include "import_once.hpp"

namespace fs = std::filesystem;

namespace {

enum class Kind { ossa, ossa_no_images, assimp_raw, assimp_post };

const char* kindName(Kind k) {
  switch (k) {
    case Kind::ossa: return "ossa";
    case Kind::ossa_no_images: return "ossa_no_images";
    case Kind::assimp_raw: return "assimp_raw";
    case Kind::assimp_post: return "assimp_post";
  }
  return "?";
}

/// One import; returns false on failure (message on stderr). Keeps the result
/// alive until it returns.
bool importOnce(Kind kind, const fs::path& file) {
  if (kind == Kind::ossa || kind == Kind::ossa_no_images) {
    std::optional<ossa::ModelAsset> asset;
    const bool ok = ossa::bench::importWithOssa(file, asset, kind == Kind::ossa);
    benchmark::DoNotOptimize(asset);
    return ok;
  }
#ifdef OSSA_HAVE_ASSIMP
  Assimp::Importer importer;
  const bool ok = ossa::bench::importWithAssimp(file, kind == Kind::assimp_post, importer);
  benchmark::DoNotOptimize(importer);
  return ok;
#else
  return false;
#endif
}

struct Rss {
  double peak_mb = 0, delta_mb = 0;
  bool ok = false;
};

/// Peak RSS of one import in a fresh process (fork + exec of the importer's child program).
Rss measureRss(Kind kind, const fs::path& file) {
  static std::map<std::string, Rss> cache;  // one child per (importer, file) per run
  const std::string key = std::string(kindName(kind)) + "|" + file.string();
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  Rss r;
  const std::string child = kind == Kind::ossa ? OSSA_BENCH_CHILD_DIR "/bench_import_child_ossa" : OSSA_BENCH_CHILD_DIR "/bench_import_child_assimp";
  const char* arg = kind == Kind::ossa ? "ossa" : kind == Kind::assimp_raw ? "raw" : "post";
  int fds[2];
  if (pipe(fds) != 0) return r;
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], STDOUT_FILENO);
    close(fds[0]);
    close(fds[1]);
    const std::string f = file.string();
    execl(child.c_str(), child.c_str(), arg, f.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(fds[1]);
  std::string text;
  char buf[256];
  ssize_t n;
  while ((n = read(fds[0], buf, sizeof buf)) > 0) text.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  long before = 0, after = 0;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && std::sscanf(text.c_str(), "%ld %ld", &before, &after) == 2) {
    r.peak_mb = double(after) / 1024.0;
    r.delta_mb = double(after - before) / 1024.0;
    r.ok = true;
  }
  cache[key] = r;
  return r;
}

void BM_Import(benchmark::State& state, Kind kind, fs::path file) {
  std::error_code ec;
  auto bytes = fs::file_size(file, ec);
  // A .gltf's buffer is read too: count the FILE.bin beside it (ossa_to_gltf's layout).
  if (!ec && file.extension() == ".gltf") {
    std::error_code bin_ec;
    const auto bin = fs::file_size(fs::path(file).replace_extension(".bin"), bin_ec);
    if (!bin_ec) bytes += bin;
  }
  if (ec) {
    state.SkipWithError(("missing file " + file.string()).c_str());
    return;
  }
  for (auto _ : state) {
    if (!importOnce(kind, file)) {
      state.SkipWithError("import failed");
      return;
    }
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes) * state.iterations());
  const Rss rss = kind == Kind::ossa_no_images ? Rss{} : measureRss(kind, file);
  state.counters["peak_rss_mb"] = rss.peak_mb;
  state.counters["peak_rss_delta_mb"] = rss.delta_mb;
  state.counters["file_mb"] = double(bytes) / (1024.0 * 1024.0);
}

}  // namespace

int main(int argc, char** argv) {
  // The allocator as the ossa program sets it. With glibc's defaults the process falls into
  // one of two regimes, depending on which blocks were freed first: the same glTF import
  // took 12 or 78 ms (fresh mmap'd pages, ~7 800 page faults per import) from one run of
  // this program to the next. Assimp's figures are the same either way (docs/performance.md).
  ossa::keepFrameMemoryInHeap();
  const fs::path data = OSSA_BENCH_DATA_DIR;
  const fs::path corpus = OSSA_CORPUS_DIR;
  const fs::path gltf_corpus = OSSA_GLTF_CORPUS_DIR;
  struct File {
    std::string label;
    fs::path path;
    bool large;
    bool gltf = false;
  };
  const std::vector<File> files = {
      {"large.dae", data / "large.dae", true},
      {"large_polylist.dae", data / "large_polylist.dae", true},
      {"astroBoy_walk.dae", corpus / "SaschaWillems_Vulkan/data/models/astroboy/astroBoy_walk.dae", false},
      {"model.dae", corpus / "TheThinMatrix_OpenGL-Animation/Resources/res/model.dae", false},
      {"large.gltf", data / "large.gltf", true, true},
      {"Fox.glb", gltf_corpus / "fox/Fox.glb", false, true},
  };
#if defined(OSSA_HAVE_GLTF)
  constexpr bool have_gltf = true;
#else
  constexpr bool have_gltf = false;
#endif
  const char* slow_env = std::getenv("OSSA_BENCH_SLOW");
  [[maybe_unused]] const bool slow = slow_env && std::strcmp(slow_env, "1") == 0;  // Assimp only

  // Process CPU time: the COLLADA parse hands work to a helper thread, which the calling
  // thread's CPU time would leave out. Wall time is reported beside it.
  auto add = [](const std::string& name, Kind kind, const fs::path& path) {
    return benchmark::RegisterBenchmark(name.c_str(), BM_Import, kind, path)
        ->Unit(benchmark::kMillisecond)
        ->MeasureProcessCPUTime();
  };
  for (const File& f : files) {
    if (!f.gltf || have_gltf) add("BM_Import_Ossa/" + f.label, Kind::ossa, f.path);
    // Assimp's raw import decodes no texture: the glTF files are timed without decoding too.
    if (f.gltf && have_gltf) add("BM_Import_Ossa_NoImages/" + f.label, Kind::ossa_no_images, f.path);
#ifdef OSSA_HAVE_ASSIMP
    add("BM_Import_Assimp_Raw/" + f.label, Kind::assimp_raw, f.path);
    if (!f.large) {
      if (f.label == "astroBoy_walk.dae" || f.label == "Fox.glb" || slow)
        add("BM_Import_Assimp_Post/" + f.label, Kind::assimp_post, f.path);
    } else if (slow) {
      add("BM_Import_Assimp_Post/" + f.label, Kind::assimp_post, f.path)->Iterations(1);
    }
#endif
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
