// libFuzzer target for the glTF 2.0 importer, like fuzz_collada.cpp.
//
// Each input is written to one in-memory file (fuzz_support.hpp: memfd_create,
// imported through /proc/self/fd/N, which has no extension, so the importer
// must tell .glb from .gltf by content). External buffers and images resolve
// against /proc/self/fd/ and are not found, so the seeds carry their buffers
// inside: .glb files and data URIs. Images are not decoded (load_images =
// false); paths outside the model's folder stay refused.
//
// Any outcome is fine (a ModelAsset or an Error); what must never happen is a
// crash, a sanitizer report, a hang (-timeout), a huge allocation
// (-rss_limit_mb / -malloc_limit_mb) or a ModelAsset that breaks the contract
// the renderer relies on.
#include <cstddef>
#include <cstdint>
#include <memory>

#include "fuzz_support.hpp"
#include "ossa/gltf/gltf_importer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static ossa::fuzz::Sink sink("fuzz_gltf.glb");
  static const std::unique_ptr<ossa::Importer> importer = ossa::makeGltfImporter();
  static const ossa::ImportOptions options = [] {
    ossa::ImportOptions o;
    o.load_images = false;
    return o;
  }();
  sink.write(data, size);
  auto result = importer->import(sink.path, options);
  // The plugin leaves validate() to ImporterRegistry::import, which calls it on
  // every asset (docs/plugins.md); the invariants are checked on what passes it.
  if (result && result->validate()) {
    ossa::fuzz::checkInvariants(*result);
  } else if (!result) {
    (void)result.error().str();
  }
  return 0;
}
