#pragma once
// The COLLADA (.dae) importer plugin: reads COLLADA 1.4.1 (and the parts of 1.5
// that use the same elements) into a plain ModelAsset in engine space.
// Stateless: all parse state lives inside import(), so one instance may serve
// several threads. See docs/collada.md for what is supported and why.
#include <memory>

#include "ossa/assets/importer.hpp"

namespace ossa {

class ColladaImporter final : public Importer {
 public:
  /// "collada".
  std::string_view name() const override;
  /// {".dae"}.
  std::vector<std::string> extensions() const override;
  /// True when "<COLLADA" appears in `head`.
  bool sniff(std::string_view head) const override;
  /// Reads `path`. On failure the Error carries the file, the 1-based XML line,
  /// the element path and a plain message; nothing is returned partially.
  Result<ModelAsset> import(const std::filesystem::path& path, const ImportOptions& options) const override;
};

/// A new COLLADA importer, for ImporterRegistry::add().
std::unique_ptr<Importer> makeColladaImporter();

}  // namespace ossa
