// The glTF 2.0 importer: the phases of one import, and the boundary where
// internal failures become an Error (nothing is thrown out of import()).
#include <new>

#include "gltf_internal.hpp"
#include "ossa/gltf/gltf_importer.hpp"

namespace ossa {
namespace {

class GltfImporter final : public Importer {
 public:
  std::string_view name() const override { return "gltf"; }
  std::vector<std::string> extensions() const override { return {".gltf", ".glb"}; }
  bool sniff(std::string_view head) const override;
  Result<ModelAsset> import(const std::filesystem::path& path, const ImportOptions& options) const override;
};

bool GltfImporter::sniff(std::string_view head) const {
  if (head.starts_with("glTF")) return true;
  std::size_t i = 0;
  if (head.starts_with("\xEF\xBB\xBF")) i = 3;
  while (i < head.size() && (head[i] == ' ' || head[i] == '\t' || head[i] == '\n' || head[i] == '\r')) ++i;
  if (i >= head.size() || head[i] != '{') return false;
  if (head.find("\"asset\"") != std::string_view::npos) return true;
  // "asset" may come after a long first array (keys sorted: "accessors" first): two other glTF keys do.
  int keys = 0;
  for (std::string_view k : {"\"accessors\"", "\"bufferViews\"", "\"buffers\"", "\"meshes\"", "\"nodes\"", "\"scenes\""})
    keys += head.find(k) != std::string_view::npos ? 1 : 0;
  return keys >= 2;
}

void importPhases(gltf::Doc& doc) {
  gltf::readDocument(doc);
  gltf::loadBuffers(doc);
  gltf::checkDeadline(doc);
  gltf::readNodes(doc);
  gltf::readImages(doc);
  gltf::readMaterials(doc);
  gltf::readMeshes(doc);
  gltf::checkDeadline(doc);
  gltf::readAnimations(doc);
}

Result<ModelAsset> GltfImporter::import(const std::filesystem::path& path, const ImportOptions& options) const {
  ModelAsset asset;
  asset.format = "gltf";
  asset.path = path;
  gltf::Doc doc;
  doc.file = path;
  doc.options = &options;
  doc.deadline = Deadline::after(options.limits.import_seconds);
  doc.asset = &asset;
  try {
    importPhases(doc);
  } catch (gltf::Fail& f) {
    return std::move(f.error);
  } catch (const std::bad_alloc&) {
    Error e = makeError(Errc::out_of_memory, "out of memory while importing");
    e.file = path.string();
    return e;
  } catch (const std::exception& ex) {  // a JSON type error the walker did not foresee
    Error e = makeError(Errc::invalid_data, std::string("malformed glTF: ") + ex.what());
    e.file = path.string();
    return e;
  }
  return asset;
}

}  // namespace

std::unique_ptr<Importer> makeGltfImporter() { return std::make_unique<GltfImporter>(); }

}  // namespace ossa
