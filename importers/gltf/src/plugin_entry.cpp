// The loadable-module entry point: ImporterRegistry::loadModule() looks up
// `ossa_create_importer` and takes ownership of the importer it returns.
#include "ossa/gltf/gltf_importer.hpp"

extern "C" __attribute__((visibility("default"))) ossa::Importer* ossa_create_importer(int abi) {
  if (abi != ossa::kImporterAbi) return nullptr;
  return ossa::makeGltfImporter().release();
}
