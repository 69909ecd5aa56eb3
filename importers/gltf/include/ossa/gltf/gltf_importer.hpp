#pragma once
// The glTF 2.0 importer plugin: reads .gltf (JSON with external or data-URI
// buffers and images) and .glb (binary container) into a plain ModelAsset in
// engine space (glTF is already right-handed, +Y up, metres). Stateless: all
// parse state lives inside import(), so one instance may serve several
// threads. See docs/gltf.md for what is supported and how PBR is mapped.
#include <memory>

#include "ossa/assets/importer.hpp"

namespace ossa {

/// A new glTF 2.0 importer ("gltf", extensions .gltf and .glb), for ImporterRegistry::add().
/// Errors carry the file and a JSON pointer (Error::element, e.g.
/// "/meshes/0/primitives/1/indices") and a plain message.
std::unique_ptr<Importer> makeGltfImporter();

}  // namespace ossa
