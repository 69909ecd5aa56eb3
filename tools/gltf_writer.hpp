#pragma once
// Writes a ModelAsset as glTF 2.0: `OUT.gltf` with its buffer in `OUT.bin`
// beside it, or one `OUT.glb`. Whatever an importer read can be written out
// again (ossa_to_gltf); the sample's glTF twin, the benchmark's large glTF and
// the fuzz seeds are made this way. Tool code: not part of the engine.
//
// What is written (docs/sample.md, "glTF"):
//   - every skeleton node, same names, parents and rest TRS, in the same order
//     (a `matrix` for a node no clip animates whose rest matrix has shear);
//   - rigid meshes on their node (several on one node become primitives of one mesh);
//   - skinned meshes with a skin (joints, inverseBindMatrices) on the non-joint
//     node named like the mesh (COLLADA's instance_controller node), else on a new root;
//     a bind_shape that is not the identity is baked into positions and normals;
//   - POSITION (with min/max), NORMAL, TEXCOORD_0, JOINTS_0 (u16), WEIGHTS_0, and
//     u16 or u32 indices; morph targets as dense POSITION/NORMAL deltas with the
//     channels' default weights, animated weights as one `weights` channel per
//     mesh (keys at the union of its tracks' times);
//   - every clip as an animation of the same name, T/R/S channels, LINEAR or STEP,
//     key times as the clip has them (document time);
//   - materials as pbrMetallicRoughness (base colour x opacity, the texture,
//     metallic 0, roughness from the Blinn-Phong exponent), emission, alpha mode
//     and cutoff; constant shading as KHR_materials_unlit;
//   - images by a URI relative to the output folder (the file is not copied).
#include <filesystem>
#include <string>
#include <vector>

#include "ossa/assets/model_asset.hpp"
#include "ossa/core/result.hpp"

namespace ossa::tools {

/// Writes `asset` to `out` (.gltf + .bin, or .glb by the extension). Returns the
/// things that could not be written exactly (one line each), or an io error.
Result<std::vector<std::string>> writeGltf(const ModelAsset& asset, const std::filesystem::path& out);

}  // namespace ossa::tools
