// libFuzzer target for the COLLADA importer (issue 7 §1).
//
// The importer's only entry point takes a path (it needs the model's folder to
// resolve image URIs), so each input is written to one in-memory file
// (memfd_create, no disk traffic) and imported through /proc/self/fd/N; when
// memfd is unavailable a temp file under $TMPDIR is used. Images are not
// decoded (load_images = false) and paths outside the model's folder stay
// refused, so fuzzed URIs never touch the host's files beyond a stat().
//
// Any outcome is fine (a ModelAsset or an Error); what must never happen is a
// crash, a sanitizer report, a hang (-timeout) or a huge allocation
// (-rss_limit_mb / -malloc_limit_mb).
#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "ossa/collada/collada_importer.hpp"

namespace {

struct Sink {
  int fd = -1;
  std::filesystem::path path;

  Sink() {
#ifdef MFD_CLOEXEC
    fd = memfd_create("fuzz_collada.dae", MFD_CLOEXEC);
    if (fd >= 0) {
      path = "/proc/self/fd/" + std::to_string(fd);
      return;
    }
#endif
    const char* tmp = std::getenv("TMPDIR");
    path = std::filesystem::path(tmp && *tmp ? tmp : "/tmp") / ("fuzz_collada_" + std::to_string(getpid()) + ".dae");
    fd = open(path.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    if (fd < 0) {
      std::perror("fuzz_collada: cannot create the input file");
      std::abort();
    }
  }

  void write(const std::uint8_t* data, std::size_t size) {
    if (ftruncate(fd, 0) != 0 || lseek(fd, 0, SEEK_SET) != 0) std::abort();
    std::size_t done = 0;
    while (done < size) {
      ssize_t n = ::write(fd, data + done, size - done);
      if (n <= 0) std::abort();
      done += static_cast<std::size_t>(n);
    }
  }
};

/// The ModelAsset contract (model_asset.hpp) that the renderer relies on: an
/// import that "succeeds" with inconsistent data would crash later, on the GPU
/// path, so a violation is reported as a crash here.
[[noreturn]] void violated(const char* what) {
  std::fprintf(stderr, "fuzz_collada: ModelAsset invariant violated: %s\n", what);
  std::abort();
}

void checkInvariants(const ossa::ModelAsset& a) {
  const auto& sk = a.skeleton;
  const std::size_t nodes = sk.names.size();
  if (sk.parents.size() != nodes || sk.rest.size() != nodes || sk.is_joint.size() != nodes) violated("skeleton array sizes");
  for (std::size_t i = 0; i < nodes; ++i)
    if (sk.parents[i] >= static_cast<std::int32_t>(i) || sk.parents[i] < -1) violated("skeleton parent not before child");
  for (const ossa::MeshData& m : a.meshes) {
    const std::size_t n = m.positions.size();
    if (m.normals.size() != n) violated("normals size");
    if (!m.uvs.empty() && m.uvs.size() != n) violated("uvs size");
    if (m.joints.size() != n || m.weights.size() != n) violated("joints/weights size");
    if (m.indices.size() % 3 != 0) violated("indices not a triangle list");
    for (std::uint32_t i : m.indices)
      if (i >= n) violated("index out of range");
    if (m.material >= 0 && static_cast<std::size_t>(m.material) >= a.materials.size()) violated("material index");
    for (const auto& j : m.joints)
      for (int k = 0; k < 4; ++k)
        if (j[k] >= m.skin.joints.size() && !(m.skin.joints.empty() && j[k] == 0)) violated("joint index out of range");
    for (std::int32_t j : m.skin.joints)
      if (j < 0 || static_cast<std::size_t>(j) >= nodes) violated("skin joint names no skeleton node");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Sink sink;
  static const ossa::ColladaImporter importer;
  static const ossa::ImportOptions options = [] {
    ossa::ImportOptions o;
    o.load_images = false;
    return o;
  }();
  sink.write(data, size);
  auto result = importer.import(sink.path, options);
  if (result) {
    checkInvariants(*result);
  } else {
    (void)result.error().str();
  }
  return 0;
}
