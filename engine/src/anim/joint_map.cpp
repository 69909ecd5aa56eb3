#include "ossa/anim/joint_map.hpp"

#include <algorithm>

namespace ossa::anim {
namespace {

using Description = std::vector<JointMapEntry>;

/// One skeleton's humanoid bones: canonical bone <-> node.
struct Side {
  std::vector<std::int32_t> node_of_bone;  ///< per canonical bone, -1 = absent
  std::vector<std::int32_t> bone_of_node;  ///< per node, -1 = none
  std::string names;                       ///< "file", a convention's name or "none"
};

Error entryError(Errc code, const JointMapSpec& spec, const JointMapEntry& e, std::string message) {
  Error err = makeError(code, std::move(message));
  err.file = spec.file;
  err.element = e.at;
  return err;
}

Status checkBones(const JointMapSpec& spec) {
  for (const Description& d : spec.humanoids)
    for (const JointMapEntry& e : d) {
      if (humanoidBone(e.key) < 0)
        return entryError(Errc::invalid_argument, spec, e,
                          "'" + e.key + "' is not a humanoid bone (hips, spine, chest, upperChest, neck, head, "
                                        "leftUpperArm, ...: docs/animation.md, \"Retargeting\")");
      if (e.value.empty()) return entryError(Errc::invalid_argument, spec, e, "the joint name is empty");
    }
  return {};
}

/// The first entry of `d` that names no node of `s`, or null when `d` describes `s`.
const JointMapEntry* missing(const Description& d, const SkeletonData& s) {
  for (const JointMapEntry& e : d)
    if (s.find(e.value) < 0) return &e;
  return nullptr;
}

Side emptySide(const SkeletonData& s) {
  Side side;
  side.node_of_bone.assign(humanoidBones().size(), -1);
  side.bone_of_node.assign(s.size(), -1);
  return side;
}

Side describedSide(const SkeletonData& s, const Description& d) {
  Side side = emptySide(s);
  side.names = "file";
  for (const JointMapEntry& e : d) {
    const std::int32_t bone = humanoidBone(e.key), node = s.find(e.value);
    side.node_of_bone[static_cast<std::size_t>(bone)] = node;
    side.bone_of_node[static_cast<std::size_t>(node)] = bone;
  }
  return side;
}

Side conventionSide(const SkeletonData& s) {
  Side side = emptySide(s);
  const HumanoidConvention c = detectConvention(s);
  side.names = conventionName(c);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::int32_t bone = humanoidBoneOf(c, s.names[i]);
    if (bone < 0 || side.node_of_bone[static_cast<std::size_t>(bone)] >= 0) continue;
    side.node_of_bone[static_cast<std::size_t>(bone)] = static_cast<std::int32_t>(i);
    side.bone_of_node[i] = bone;
  }
  return side;
}

/// The sides of target and source: each from the first description that fits it, else its convention.
Result<std::pair<Side, Side>> sides(const SkeletonData& from, const SkeletonData& to, const JointMapSpec& spec) {
  OSSA_TRY(checkBones(spec));
  const Description* target = nullptr;
  const Description* source = nullptr;
  for (const Description& d : spec.humanoids) {
    const bool fits_target = !missing(d, to), fits_source = !missing(d, from);
    if (!fits_target && !fits_source) {
      const JointMapEntry& e = *missing(d, to);
      return entryError(Errc::not_found, spec, e,
                        "the target skeleton has no joint '" + e.value + "', and the description does not fit the source (" +
                            std::string(missing(d, from)->value) + " is not there either)");
    }
    if (fits_target && !target) target = &d;
    if (fits_source && !source) source = &d;
  }
  return std::pair{target ? describedSide(to, *target) : conventionSide(to),
                   source ? describedSide(from, *source) : conventionSide(from)};
}

Status applyPairs(const SkeletonData& from, const SkeletonData& to, const JointMapSpec& spec, JointMap& map) {
  for (const JointMapEntry& e : spec.pairs) {
    const std::int32_t t = to.find(e.key);
    if (t < 0) return entryError(Errc::not_found, spec, e, "the target skeleton has no joint '" + e.key + "'");
    std::int32_t s = -1;
    if (!e.value.empty() && (s = from.find(e.value)) < 0)
      return entryError(Errc::not_found, spec, e, "the source skeleton has no joint '" + e.value + "'");
    map.source[static_cast<std::size_t>(t)] = s;
  }
  return {};
}

}  // namespace

std::size_t JointMap::mappedCount() const {
  return static_cast<std::size_t>(std::count_if(source.begin(), source.end(), [](std::int32_t s) { return s >= 0; }));
}

JointMap JointMap::identity(const SkeletonData& skeleton) {
  JointMap m;
  m.bone.assign(skeleton.size(), -1);
  m.source_bone = m.bone;
  for (std::size_t i = 0; i < skeleton.size(); ++i) m.source.push_back(static_cast<std::int32_t>(i));
  m.root = skeleton.size() > 0 ? 0 : -1;
  m.target_names = m.source_names = "identity";
  return m;
}

Result<JointMap> mapJoints(const SkeletonData& from, const SkeletonData& to, const JointMapSpec& spec) {
  auto both = sides(from, to, spec);
  if (!both) return both.error();
  const Side& target = both->first;
  const Side& source = both->second;
  JointMap map;
  map.target_names = target.names;
  map.source_names = source.names;
  map.bone = target.bone_of_node;
  map.source_bone = source.bone_of_node;
  map.source.assign(to.size(), -1);
  for (std::size_t i = 0; i < to.size(); ++i) {
    const std::int32_t bone = target.bone_of_node[i];
    if (bone >= 0) map.source[i] = source.node_of_bone[static_cast<std::size_t>(bone)];
    if (map.source[i] < 0 && i < to.is_joint.size() && to.is_joint[i]) map.source[i] = from.find(to.names[i]);
  }
  OSSA_TRY(applyPairs(from, to, spec, map));
  const std::int32_t hips = target.node_of_bone[0];
  if (hips >= 0 && map.source[static_cast<std::size_t>(hips)] >= 0) {
    map.root = hips;
  } else {
    const auto first = std::find_if(map.source.begin(), map.source.end(), [](std::int32_t s) { return s >= 0; });
    map.root = first == map.source.end() ? -1 : static_cast<std::int32_t>(first - map.source.begin());
  }
  return map;
}

}  // namespace ossa::anim
