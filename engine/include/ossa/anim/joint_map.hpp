#pragma once
// JointMap: which joint of a source skeleton each joint of a target skeleton
// follows when a clip is retargeted (retarget.hpp).
//
// mapJoints(from, to, spec) builds it in three steps, later steps winning:
//   1. Humanoid bones. Each skeleton gets a table canonical bone -> node
//      (humanoid.hpp): from the first of spec.humanoids whose every joint name
//      is a node of that skeleton (the target is tried first), else from the
//      convention detectConvention() finds. A target node whose bone the source
//      has follows the source's node of that bone.
//   2. Same names. A target joint (SkeletonData::is_joint) step 1 left unmapped
//      follows the source node of the same name, if there is one.
//   3. spec.pairs: target joint -> source joint, as written; an empty source
//      name unmaps the target joint.
// The root, whose translation is transferred, is the target node mapped as
// `hips`, else the first mapped node (parents come first: the topmost).
//
// Errors (Errc::not_found / invalid_argument), each naming the entry's `at`
// (a JSON pointer when the spec came from a file) in Error::element and
// spec.file in Error::file: an unknown canonical bone; a humanoid
// description naming a joint neither skeleton has; a pair naming a joint the
// target (key) or the source (value) does not have. Nothing is returned then.
#include <cstdint>
#include <string>
#include <vector>

#include "ossa/anim/humanoid.hpp"
#include "ossa/assets/model_asset.hpp"
#include "ossa/core/result.hpp"

namespace ossa::anim {

/// The correspondence of a target skeleton's nodes to a source skeleton's.
struct JointMap {
  std::vector<std::int32_t> source;  ///< per target node: the source node it follows, -1 = unmapped (keeps its rest pose)
  std::vector<std::int32_t> bone;    ///< per target node: its canonical humanoid bone (humanoidBones()), -1 = none
  std::vector<std::int32_t> source_bone;  ///< per source node: its canonical humanoid bone, -1 = none
  std::int32_t root = -1;            ///< the target node whose translation follows the source's (the hips); -1: none
  std::string target_names;          ///< how the target's bones were named: a convention, "file" or "none"
  std::string source_names;          ///< the same for the source

  /// Number of mapped target nodes.
  std::size_t mappedCount() const;
  /// The identity map of a skeleton onto itself (every node follows itself; root: the first node).
  static JointMap identity(const SkeletonData& skeleton);
};

/// One entry of a map description: `key` -> `value`, written at `at` (for messages).
struct JointMapEntry {
  std::string key;    ///< a canonical bone (humanoid) or a target joint (pairs)
  std::string value;  ///< a joint name; empty in pairs: unmapped
  std::string at;     ///< where the entry was written, e.g. the JSON pointer "/humanoid/hips"
};

/// What a map file says (the app reads JSON into it; the engine reads no file).
struct JointMapSpec {
  /// Humanoid descriptions of one skeleton each: canonical bone -> that skeleton's joint name.
  std::vector<std::vector<JointMapEntry>> humanoids;
  std::vector<JointMapEntry> pairs;  ///< target joint -> source joint, applied last
  std::string file;                  ///< the file the entries came from, for Error::file; may be empty
};

/// The map of `to`'s nodes onto `from`'s, as the top of this file says. An
/// empty spec maps by the detected conventions, then by name.
Result<JointMap> mapJoints(const SkeletonData& from, const SkeletonData& to, const JointMapSpec& spec = {});

}  // namespace ossa::anim
