#pragma once
// --retarget auto|off|MAP.json: clips of another file retargeted onto a model
// (engine/include/ossa/anim/retarget.hpp; docs/animation.md, "Retargeting"),
// and the map files the program reads for it. The engine reads no file: this
// is where the JSON becomes an anim::JointMapSpec.
#include <string>
#include <vector>

#include "ossa/anim/joint_map.hpp"
#include "ossa/assets/importer.hpp"
#include "ossa/assets/model_asset.hpp"
#include "ossa/core/result.hpp"
#include "ossa/render/model_resources.hpp"

namespace ossa::app {

/// What a map file (or --retarget auto) says: the joint map and the reference pose.
struct RetargetSpec {
  anim::JointMapSpec map;
  /// "tpose": both skeletons' bind poses with the humanoid limbs straightened
  /// (anim::tposeReference, the default); "bind": the bind poses as they are.
  std::string reference = "tpose";
};

/// Reads a map file: {"humanoid": {"BONE": "JOINT", ...}, "map": {"TARGET": "SOURCE" | null, ...},
/// "reference": "tpose" | "bind"} ("humanoid" or "map" or both; "comment" is ignored). Errors
/// name the file and the JSON pointer of the entry (Error::element), or the line and column of
/// a syntax error.
Result<RetargetSpec> readJointMapFile(const std::string& path);

/// The file beside `path` that describes its skeleton for `--retarget auto`: STEM.retarget.json.
std::string sidecarMapFile(const std::string& path);

/// What `--retarget` says, for a model file and a clip file: `auto` the humanoid sections of
/// their sidecar map files (those that exist; the model's first), MAP.json that file.
Result<RetargetSpec> retargetSpec(const std::string& retarget, const std::string& model_path,
                                        const std::string& clips_path);

/// The two skeletons of a retarget and their reference poses (anim::referencePose).
struct RetargetPair {
  const SkeletonData* source = nullptr;
  std::vector<mat4> source_reference;
  const SkeletonData* target = nullptr;
  std::vector<mat4> target_reference;
};
/// The skeletons of `target` (a loaded model) and `source` (an imported clip file) and their
/// reference poses: the bind poses, straightened into T-poses by `map`'s bones when `reference` is "tpose".
RetargetPair retargetPair(const ModelResources& target, const ModelAsset& source, const anim::JointMap& map,
                          const std::string& reference);

/// The clips of `source` (read from `clips_path`) for `target` (read from `model_path`):
/// `off` as they are (they bind by joint name), else retargeted with the map `retarget` selects
/// (`ik`: feet and hands placed by two-bone IK, anim::RetargetOptions::ik).
Result<std::vector<ClipData>> clipsFor(const ModelResources& target, const std::string& model_path,
                                       const ModelAsset& source, const std::string& clips_path,
                                       const std::string& retarget, bool ik = false);

/// inspect --retarget OTHER [--retarget-map auto|MAP.json]: the map of MODEL's joints onto
/// OTHER's (OTHER's clips played on MODEL) and the joints left unmapped, as text or JSON.
int runInspectRetarget(const std::string& model, const std::string& other, const std::string& map, bool json,
                       const ImportOptions& options);

}  // namespace ossa::app
