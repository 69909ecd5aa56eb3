// LodCache: levels of detail on disk (ossa/render/lod_cache.hpp).
#include "ossa/render/lod_cache.hpp"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

#include "ossa/assets/image_io.hpp"

namespace ossa {
namespace {

constexpr char kMagic[8] = {'O', 'S', 'S', 'A', 'L', 'O', 'D', '\0'};
constexpr std::uint32_t kFormat = 2;  ///< the entry layout below and how the chain is made; a change makes every old entry stale

/// FNV-1a over bytes, and a second, unrelated 64-bit hash: 128 bits of key between them
/// (a hand-written hash: a few lines, where a library would add a dependency for nothing).
struct Hasher {
  std::uint64_t a = 0xcbf29ce484222325ull, b = 0x9e3779b97f4a7c15ull;
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      a = (a ^ p[i]) * 0x100000001b3ull;
      b = (b ^ p[i]) * 0xff51afd7ed558ccdull;
      b ^= b >> 29;
    }
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    const std::uint64_t n = v.size();
    bytes(&n, sizeof n);
    bytes(v.data(), v.size() * sizeof(T));
  }
  template <class T>
  void pod(const T& v) { bytes(&v, sizeof v); }
};

std::uint64_t checksum(std::span<const char> data) {
  Hasher h;
  h.bytes(data.data(), data.size());
  return h.a;
}

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

template <class T>
void putVec(std::string& out, const std::vector<T>& v) {
  put(out, static_cast<std::uint32_t>(v.size()));
  out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

/// Reads what put() wrote; any read past the end leaves `ok` false.
struct Reader {
  std::span<const char> in;
  std::size_t at = 0;
  bool ok = true;
  template <class T>
  T get() {
    T v{};
    if (in.size() - at < sizeof(T)) {
      ok = false;
      return v;
    }
    std::memcpy(&v, in.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  /// A counted vector of at most `max` elements.
  template <class T>
  bool vec(std::vector<T>& out, std::size_t max) {
    const auto n = get<std::uint32_t>();
    if (!ok || n > max || n > (in.size() - at) / sizeof(T)) return ok = false;
    out.resize(n);
    std::memcpy(out.data(), in.data() + at, n * sizeof(T));
    at += n * sizeof(T);
    return true;
  }
};

Error bad(const std::string& what) { return makeError(Errc::invalid_data, "levels-of-detail cache entry: " + what); }

/// The errors of a chain of `levels`: finite, non-negative, non-decreasing.
bool errorsOk(const std::array<float, kMaxLodLevels>& e, int levels) {
  for (int k = 0; k < levels; ++k) {
    const float v = e[std::size_t(k)];
    if (!std::isfinite(v) || v < 0.0f || (k > 0 && v < e[std::size_t(k - 1)])) return false;
  }
  return true;
}

/// The index ranges, indices and vertex order of `lod` against the mesh's counts.
Status checkLevels(const MeshLod& lod, std::size_t vertices, std::size_t triangles) {
  if (lod.gpu.levels.size() != std::size_t(lod.levels)) return bad("its level count and its index ranges disagree");
  for (std::size_t k = 0; k < lod.gpu.levels.size(); ++k) {
    const gpu::IndexRange r = lod.gpu.levels[k];
    if (std::uint64_t(r.first) + r.count > lod.gpu.indices.size() || r.count % 3 != 0)
      return bad("level " + std::to_string(k) + "'s index range is outside its indices");
  }
  if (lod.gpu.levels[0].count != 3 * triangles) return bad("level 0 is not the mesh's triangles (a stale entry)");
  for (const std::uint32_t i : lod.gpu.indices)
    if (i >= vertices) return bad("an index is past the mesh's " + std::to_string(vertices) + " vertices");
  if (lod.gpu.vertex_order.size() != vertices) return bad("its vertex order is not one per vertex");
  std::vector<bool> seen(vertices, false);
  for (const std::uint32_t v : lod.gpu.vertex_order) {
    if (v >= vertices || seen[v]) return bad("its vertex order is not a permutation");
    seen[v] = true;
  }
  return {};
}

}  // namespace

std::string LodKey::hex() const {
  char text[33];
  std::snprintf(text, sizeof text, "%016llx%016llx", static_cast<unsigned long long>(a), static_cast<unsigned long long>(b));
  return text;
}

LodKey lodKey(const MeshData& mesh, const LodOptions& options) {
  Hasher h;
  h.pod(kFormat);
  h.pod(MESHOPTIMIZER_VERSION);
  h.vec(mesh.positions);
  h.vec(mesh.normals);
  h.vec(mesh.uvs);
  h.vec(mesh.indices);
  h.vec(mesh.joints);
  h.vec(mesh.weights);
  h.vec(mesh.skin.joints);
  h.vec(mesh.skin.inverse_bind);
  h.pod(mesh.skin.bind_shape);
  h.pod(options.max_levels);
  h.pod(options.ratio);
  h.pod(options.min_shrink);
  h.pod(options.weld_far_levels);
  h.pod(options.refine_rounds);
  h.pod(options.influence_step);
  h.pod(options.skin_bend);
  return {h.a, h.b};
}

std::string encodeLodEntry(const LodKey& key, std::size_t vertices, const MeshLod& lod) {
  std::string out(kMagic, sizeof kMagic);
  put(out, kFormat);
  put(out, key.a);
  put(out, key.b);
  put(out, static_cast<std::uint64_t>(vertices));
  put(out, static_cast<std::int32_t>(lod.levels));
  put(out, static_cast<std::int32_t>(lod.first_welded));
  put(out, lod.skin_margin);
  put(out, lod.error);
  put(out, lod.bind_error);
  putVec(out, lod.gpu.levels);
  putVec(out, lod.gpu.indices);
  putVec(out, lod.gpu.vertex_order);
  put(out, checksum(out));
  return out;
}

Result<MeshLod> decodeLodEntry(std::span<const char> bytes, const LodKey& key, std::size_t vertices,
                               std::size_t triangles) {
  if (bytes.size() < sizeof kMagic + 8 || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    return bad("not an Ossa levels-of-detail entry");
  std::uint64_t sum = 0;
  std::memcpy(&sum, bytes.data() + bytes.size() - 8, 8);
  if (sum != checksum(bytes.first(bytes.size() - 8))) return bad("its checksum does not match (a damaged file)");
  Reader r{bytes.first(bytes.size() - 8), sizeof kMagic};
  if (r.get<std::uint32_t>() != kFormat) return bad("another format version (stale)");
  const auto a = r.get<std::uint64_t>(), b = r.get<std::uint64_t>();
  if (!(LodKey{a, b} == key)) return bad("it is another mesh's entry (stale)");
  if (r.get<std::uint64_t>() != vertices) return bad("it is for another vertex count (stale)");
  MeshLod lod;
  lod.levels = r.get<std::int32_t>();
  lod.first_welded = r.get<std::int32_t>();
  lod.skin_margin = r.get<float>();
  lod.error = r.get<std::array<float, kMaxLodLevels>>();
  lod.bind_error = r.get<std::array<float, kMaxLodLevels>>();
  if (!r.ok || lod.levels < 1 || lod.levels > kMaxLodLevels || lod.first_welded < 1 ||
      lod.first_welded > kMaxLodLevels)
    return bad("its level counts are out of range");
  if (!std::isfinite(lod.skin_margin) || lod.skin_margin < 0.0f || !errorsOk(lod.error, lod.levels) ||
      !errorsOk(lod.bind_error, lod.levels))
    return bad("its errors are not finite, non-negative and non-decreasing");
  const std::size_t max_indices = std::size_t(kMaxLodLevels) * 3 * triangles;
  if (!r.vec(lod.gpu.levels, kMaxLodLevels) || !r.vec(lod.gpu.indices, max_indices) ||
      !r.vec(lod.gpu.vertex_order, vertices))
    return bad("it is truncated or its arrays are larger than the mesh allows");
  if (r.at != r.in.size()) return bad("it has bytes after its data");
  OSSA_TRY(checkLevels(lod, vertices, triangles));
  return lod;
}

std::filesystem::path LodCache::pathOf(const LodKey& key) const { return options_.dir / (key.hex() + ".lod"); }

Result<std::optional<MeshLod>> LodCache::load(const LodKey& key, const MeshData& mesh) const {
  if (!enabled()) return std::optional<MeshLod>{};
  const std::filesystem::path path = pathOf(key);
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return std::optional<MeshLod>{};  // no entry
  const std::size_t triangles = mesh.indices.size() / 3;
  const std::uint64_t largest = 256 + 16 * std::uint64_t(kMaxLodLevels) + 4ull * kMaxLodLevels * 3 * triangles +
                                4ull * mesh.positions.size();
  auto failed = [&](const Error& e) {
    Error out = e;
    out.file = path.string();
    return out;
  };
  if (size > largest) return failed(bad("it is larger than any chain of this mesh"));
  std::ifstream in(path, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (!in.good() && !in.eof()) return failed(makeError(Errc::io, "cannot read the levels-of-detail cache entry"));
  auto lod = decodeLodEntry(bytes, key, mesh.positions.size(), triangles);
  if (!lod) return failed(lod.error());
  std::filesystem::last_write_time(path, std::filesystem::file_time_type::clock::now(), ec);  // recently used
  return std::optional<MeshLod>(std::move(*lod));
}

Status LodCache::store(const LodKey& key, const MeshData& mesh, const MeshLod& lod) const {
  if (!enabled()) return {};
  std::error_code ec;
  std::filesystem::create_directories(options_.dir, ec);
  if (ec) return makeError(Errc::io, "cannot create the levels-of-detail cache folder " + options_.dir.string() + ": " + ec.message());
  OSSA_TRY(writeFileAtomic(pathOf(key), encodeLodEntry(key, mesh.positions.size(), lod)));
  prune();
  return {};
}

void LodCache::prune() const {
  struct Entry {
    std::filesystem::file_time_type time;
    std::uintmax_t size;
    std::filesystem::path path;
  };
  std::vector<Entry> entries;
  std::uintmax_t total = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(options_.dir, ec)) {
    if (e.path().extension() != ".lod" || !e.is_regular_file(ec)) continue;
    const auto size = e.file_size(ec);
    const auto time = e.last_write_time(ec);
    if (ec) continue;
    entries.push_back({time, size, e.path()});
    total += size;
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& x, const Entry& y) { return x.time < y.time; });
  for (const Entry& e : entries) {
    if (total <= options_.max_bytes) break;
    if (std::filesystem::remove(e.path, ec)) total -= e.size;
  }
}

}  // namespace ossa
