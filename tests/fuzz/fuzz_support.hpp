#pragma once
// What the libFuzzer targets share (fuzz_collada.cpp, fuzz_gltf.cpp): the
// in-memory input file and the ModelAsset contract a successful import keeps.
#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "ossa/assets/model_asset.hpp"

namespace ossa::fuzz {


/// One file that holds the current input: a memfd named `name` (imported
/// through /proc/self/fd/N), or a temp file under $TMPDIR when memfd is missing.
struct Sink {
  int fd = -1;
  std::filesystem::path path;

  explicit Sink(const char* name) {
#ifdef MFD_CLOEXEC
    fd = memfd_create(name, MFD_CLOEXEC);
    if (fd >= 0) {
      path = "/proc/self/fd/" + std::to_string(fd);
      return;
    }
#endif
    const char* tmp = std::getenv("TMPDIR");
    path = std::filesystem::path(tmp && *tmp ? tmp : "/tmp") / (std::to_string(getpid()) + "_" + name);
    fd = open(path.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    if (fd < 0) {
      std::perror("fuzz: cannot create the input file");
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
[[noreturn]] inline void violated(const char* what) {
  std::fprintf(stderr, "fuzz: ModelAsset invariant violated: %s\n", what);
  std::abort();
}

inline void checkInvariants(const ossa::ModelAsset& a) {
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

}  // namespace ossa::fuzz
