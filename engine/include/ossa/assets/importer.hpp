#pragma once
// The importer plugin interface and the registry that picks a plugin for a
// file. The engine never includes an importer's header: the app or a test
// registers the plugins it wants, or loads them as modules at run time.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "ossa/assets/model_asset.hpp"
#include "ossa/core/result.hpp"

namespace ossa {

/// What one import may cost: limits a service that imports untrusted files sets
/// (`ossa --limits FILE`, docs/cli.md "Limits"). 0 means no limit. The defaults
/// are far above any real character and only stop absurd files.
struct ImportLimits {
  std::uint64_t max_file_bytes = 1ull << 30;  ///< size of the model file, checked before it is read
  std::uint64_t max_vertices = 32'000'000;    ///< vertices of all meshes
  std::uint64_t max_triangles = 32'000'000;   ///< triangles of all meshes
  std::uint64_t max_joints = 65'535;          ///< skeleton nodes that a skin names as a joint
  std::uint64_t max_clips = 10'000;           ///< animation clips
  std::uint64_t max_keys = 64'000'000;        ///< keyframes of all tracks (each time of a T, R or S track)
  double import_seconds = 0.0;                ///< wall-clock time of one import (0: no limit)
};

/// Checks an imported asset against the count limits; the first one exceeded
/// is an Errc::limit error "the model has N vertices, over the limit max_vertices = M".
/// The registry calls it after every import, whatever the plugin checked itself.
Status checkImportLimits(const ModelAsset& asset, const ImportLimits& limits);
/// The error for a count over a limit, as checkImportLimits words it.
Error limitError(std::string_view what, std::uint64_t count, std::string_view limit, std::uint64_t value);

/// A cooperative deadline: importers and loops ask expired() at safe points and
/// return an error; nothing is interrupted. Default-constructed: never expires.
class Deadline {
 public:
  using Clock = std::chrono::steady_clock;
  Deadline() = default;
  /// Expires `seconds` from now (<= 0: never).
  static Deadline after(double seconds);
  bool expired() const { return limited_ && Clock::now() >= at_; }
  bool limited() const { return limited_; }

 private:
  Clock::time_point at_{};
  bool limited_ = false;
};

/// The error of an import past ImportLimits::import_seconds (for importers that check a Deadline).
Error importTimeError(const std::filesystem::path& path, double seconds);

/// Options every importer honours.
struct ImportOptions {
  bool load_images = true;           ///< decode textures (false: only resolve paths)
  /// With load_images: false reads each image's header only (ImageData::header_only:
  /// sizes, no pixels; for reports such as `ossa inspect`, never for drawing).
  /// COLLADA still decodes images whose header declares alpha: its alpha mode reads the pixels.
  bool decode_images = true;
  bool allow_outside_paths = false;  ///< allow image paths that are absolute or leave the model's folder
  float bake_rate = 60.0f;           ///< samples per second when baking Bezier/Hermite curves to linear keys
  std::uint64_t max_image_pixels = 16384ull * 16384ull;  ///< larger images are refused before allocation
  int max_texture_size = 4096;  ///< a texture with a longer side is downscaled while decoded (0: no limit)
  /// max_texture_size is the size the caller draws at (a thumbnail), not a limit: shrinking a
  /// texture to it is no warning.
  bool texture_size_is_wanted = false;
  std::uint64_t max_texture_memory = 1ull << 30;  ///< decoded RGBA8 bytes per import; images past it are dropped (0: no limit)
  ImportLimits limits;  ///< counts, file size and time (see ImportLimits)
  /// Threads that parse one large number text (a 256 KiB+ array or index list) in
  /// pieces: 0 = two when the machine has two cores or more, 1 = the calling thread only.
  int parse_threads = 0;
};

/// One file format. Implementations are stateless: import() keeps all parse
/// state local, so one instance may serve several threads.
class Importer {
 public:
  virtual ~Importer() = default;
  /// Short lowercase name, e.g. "collada".
  virtual std::string_view name() const = 0;
  /// Lowercase extensions with the dot, e.g. {".dae"}.
  virtual std::vector<std::string> extensions() const = 0;
  /// A cheap look at the first bytes of a file: true if this looks like the format.
  virtual bool sniff(std::string_view head) const = 0;
  /// Reads the file. On failure the Error names the file, line and element.
  virtual Result<ModelAsset> import(const std::filesystem::path& path, const ImportOptions& options) const = 0;
};

/// The C entry point a plugin module exports (extern "C", see docs/plugins.md).
/// Returns a heap-allocated importer whose ownership passes to the caller, or
/// nullptr. `abi` is kImporterAbi of the host; a plugin built for another ABI returns nullptr.
inline constexpr int kImporterAbi = 7;  ///< 2: ImportOptions::limits; 3: MeshData::colors; 4: MaterialData::double_sided, emission_image; 5: ImportOptions::decode_images, ImageData::header_only; 6: MaterialData PBR parameters and texture slots, MeshData::uvs1, tangents; 7: Track keys as SharedArray
using CreateImporterFn = Importer* (*)(int abi);
inline constexpr const char* kCreateImporterSymbol = "ossa_create_importer";

/// Picks an importer by content sniff, then by extension.
class ImporterRegistry {
 public:
  ImporterRegistry();
  ~ImporterRegistry();
  ImporterRegistry(ImporterRegistry&&) noexcept;
  ImporterRegistry& operator=(ImporterRegistry&&) noexcept;

  /// Adds a plugin; later ones are tried after earlier ones.
  void add(std::unique_ptr<Importer> importer);
  /// Opens a shared library exporting kCreateImporterSymbol and adds its plugin.
  /// The library stays loaded as long as the registry lives.
  Status loadModule(const std::filesystem::path& path);
  /// The registered plugins, in order.
  std::vector<const Importer*> importers() const;
  /// The plugin for this file (sniffing its first 4 KiB), or a not_found / io error.
  Result<const Importer*> find(const std::filesystem::path& path) const;
  /// find() then import(). Checks that the path is a readable regular file no
  /// larger than options.limits.max_file_bytes first, and the result against
  /// the count and time limits (checkImportLimits).
  Result<ModelAsset> import(const std::filesystem::path& path, const ImportOptions& options = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ossa
