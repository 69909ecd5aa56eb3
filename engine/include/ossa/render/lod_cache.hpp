#pragma once
// LodCache: a mesh's levels of detail kept on disk between runs (docs/rendering.md,
// "The chain on disk"). One file per mesh, named by a 128-bit key hashed from what the
// chain depends on: the mesh's positions, normals, UVs, triangles and skin (joints,
// weights, bind shape, inverse binds), the LodOptions that shape the chain, the entry
// format and meshoptimizer's version. An entry holds the chain (its levels, vertex order,
// first welded level) and its bind-pose errors; per-clip errors are measured each run,
// when a clip first plays.
//  - Reading trusts nothing: the magic, format, key, sizes (bounded by the mesh the entry
//    is for), every index and the vertex order (a permutation), the errors (finite,
//    non-negative, non-decreasing) and a checksum over it all are checked. A corrupt,
//    truncated or stale entry is an error that says what is wrong; LodBuild then warns,
//    builds the chain anew and replaces the entry.
//  - Writing is atomic (a temporary file, then a rename), and the folder is kept under
//    max_bytes by removing its least recently used entries (a hit refreshes an entry's time).
// The library is given the folder; it reads no environment (the program picks
// $XDG_CACHE_HOME/ossa, or --cache DIR, or --cache off).
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ossa/core/result.hpp"
#include "ossa/render/mesh_lod.hpp"

namespace ossa {

struct LodCacheOptions {
  std::filesystem::path dir;                  ///< empty: no cache
  std::uint64_t max_bytes = 256ull << 20;     ///< the folder's entries are pruned to stay under this
};

/// The key of `mesh`'s chain under `options`.
struct LodKey {
  std::uint64_t a = 0, b = 0;
  std::string hex() const;
  bool operator==(const LodKey&) const = default;
};
LodKey lodKey(const MeshData& mesh, const LodOptions& options);

/// An entry's bytes for `lod`, the chain of the mesh of `key` with `vertices` vertices.
std::string encodeLodEntry(const LodKey& key, std::size_t vertices, const MeshLod& lod);
/// The chain in `bytes`, checked against `key` and the mesh it is for (`vertices`
/// vertices, `triangles` triangles at level 0). An error says what is wrong.
Result<MeshLod> decodeLodEntry(std::span<const char> bytes, const LodKey& key, std::size_t vertices,
                               std::size_t triangles);

class LodCache {
 public:
  explicit LodCache(LodCacheOptions options) : options_(std::move(options)) {}
  bool enabled() const { return !options_.dir.empty(); }
  /// The cached chain of `mesh`: nullopt-like empty result with no error when there is no
  /// entry; an error (a warning for the caller) when the entry is corrupt or stale.
  Result<std::optional<MeshLod>> load(const LodKey& key, const MeshData& mesh) const;
  /// Writes the entry atomically and prunes the folder; an error says why it could not.
  Status store(const LodKey& key, const MeshData& mesh, const MeshLod& lod) const;
  std::filesystem::path pathOf(const LodKey& key) const;

 private:
  void prune() const;
  LodCacheOptions options_;
};

}  // namespace ossa
