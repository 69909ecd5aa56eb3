#include "ossa/anim/retarget.hpp"

#include <algorithm>
#include <cmath>

#include "ossa/anim/clip.hpp"
#include "ossa/anim/humanoid.hpp"
#include "ossa/anim/ik.hpp"
#include "ossa/anim/local_to_model_job.hpp"
#include "ossa/anim/sampling_job.hpp"

namespace ossa::anim {
namespace {

/// Model-space rotation and position of every node of a reference pose.
struct Reference {
  std::vector<quat> rotation;
  std::vector<vec3> position;
};

Reference referenceOf(const RetargetSkeleton& side) {
  std::vector<mat4> rest;
  std::span<const mat4> pose = side.reference;
  if (pose.empty()) {
    rest = referencePose(*side.skeleton, {});
    pose = rest;
  }
  Reference r;
  for (const mat4& m : pose) {
    r.rotation.push_back(glm::normalize(decompose(m).rotation));
    r.position.push_back(vec3(m[3]));
  }
  return r;
}

/// The union of the clip's key times (every channel of every track), sorted; {start} when it has none.
std::vector<float> keyTimes(const ClipData& clip) {
  std::vector<float> t;
  for (const JointTrack& j : clip.tracks) {
    t.insert(t.end(), j.translation.times.begin(), j.translation.times.end());
    t.insert(t.end(), j.rotation.times.begin(), j.rotation.times.end());
    t.insert(t.end(), j.scale.times.begin(), j.scale.times.end());
  }
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  if (t.empty()) t.push_back(clip.start);
  return t;
}

Status checkSide(const RetargetSkeleton& side, const char* which) {
  if (!side.skeleton) return makeError(Errc::invalid_argument, std::string("retarget: no ") + which + " skeleton");
  if (!side.reference.empty() && side.reference.size() != side.skeleton->size())
    return makeError(Errc::invalid_argument, std::string("retarget: the ") + which + " reference pose has " +
                                                 std::to_string(side.reference.size()) + " matrices for " +
                                                 std::to_string(side.skeleton->size()) + " nodes");
  return {};
}

Status checkInputs(const RetargetSkeleton& from, const RetargetSkeleton& to, const JointMap& map) {
  OSSA_TRY(checkSide(from, "source"));
  OSSA_TRY(checkSide(to, "target"));
  const std::size_t nt = to.skeleton->size(), ns = from.skeleton->size();
  if (map.source.size() != nt)
    return makeError(Errc::invalid_argument, "retarget: the joint map has " + std::to_string(map.source.size()) +
                                                 " entries for a target of " + std::to_string(nt) + " nodes");
  for (std::int32_t s : map.source)
    if (s >= static_cast<std::int32_t>(ns) || s < -1)
      return makeError(Errc::invalid_argument, "retarget: the joint map names source node " + std::to_string(s) +
                                                   " of " + std::to_string(ns));
  if (!map.bone.empty() && map.bone.size() != nt)
    return makeError(Errc::invalid_argument, "retarget: the joint map's bones do not fit the target");
  if (map.root < -1 || map.root >= static_cast<std::int32_t>(nt))
    return makeError(Errc::invalid_argument, "retarget: the joint map's root is not a target node");
  if (map.mappedCount() == 0) return makeError(Errc::not_found, "retarget: the joint map maps no joint");
  return {};
}

/// A two-bone chain of the target: start (upper leg/arm), middle, end (foot/hand).
struct Limb {
  std::int32_t start = -1, mid = -1, end = -1;
};

/// The bake: the source sampled per key time, the target solved down its hierarchy.
struct Baker {
  const SkeletonData& from;
  const SkeletonData& to;
  const JointMap& map;
  const AnimationClip& source_clip;
  Reference ref_s, ref_t;
  float k = 1.0f;  ///< hip-height ratio target / source
  std::vector<Trs> src_local, tgt_local;
  std::vector<Limb> limbs;  ///< placed by IK (RetargetOptions::ik); empty: none
  std::vector<mat4> src_model, tgt_model;
  std::vector<quat> src_rot, tgt_rot;
  std::vector<JointTrack*> out;  ///< per target node: its track in the result, null when unmapped

  void hipRatio() {
    if (map.root < 0) return;
    const float ht = ref_t.position[static_cast<std::size_t>(map.root)].y;
    const float hs = ref_s.position[static_cast<std::size_t>(map.source[static_cast<std::size_t>(map.root)])].y;
    if (std::fabs(ht) >= 1e-6f && std::fabs(hs) >= 1e-6f) k = ht / hs;
  }

  void sourcePose(float t) {
    SamplingJob{&source_clip, t, from.rest, src_local}.run();
    LocalToModelJob{from.parents, src_local, from.rest_matrix, source_clip.animated(), mat4(1.0f), src_model}.run();
    for (std::size_t i = 0; i < from.size(); ++i) {
      const std::int32_t p = from.parents[i];
      src_rot[i] = glm::normalize((p < 0 ? quat(1, 0, 0, 0) : src_rot[static_cast<std::size_t>(p)]) * src_local[i].rotation);
    }
  }

  /// Where target node i (mapped to source node s) goes: its reference plus the source's offset from its reference, x k.
  vec3 scaledPosition(std::size_t i, std::size_t s) const {
    return ref_t.position[i] + k * (vec3(src_model[s][3]) - ref_s.position[s]);
  }

  /// The target's pose at the source's current pose: tgt_local, tgt_rot, tgt_model.
  void targetPose() {
    for (std::size_t i = 0; i < to.size(); ++i) {
      const std::int32_t p = to.parents[i];
      const quat pr = p < 0 ? quat(1, 0, 0, 0) : tgt_rot[static_cast<std::size_t>(p)];
      const mat4 pm = p < 0 ? mat4(1.0f) : tgt_model[static_cast<std::size_t>(p)];
      const std::int32_t s = map.source[i];
      Trs& local = tgt_local[i];
      local = to.rest[i];
      if (s >= 0) {
        const auto si = static_cast<std::size_t>(s);
        const quat delta = src_rot[si] * glm::conjugate(ref_s.rotation[si]);
        local.rotation = glm::normalize(glm::conjugate(pr) * (delta * ref_t.rotation[i]));
        if (static_cast<std::int32_t>(i) == map.root)
          local.translation = vec3(glm::inverse(pm) * vec4(scaledPosition(i, si), 1.0f));
      }
      tgt_rot[i] = glm::normalize(pr * local.rotation);
      tgt_model[i] = s < 0 ? pm * to.rest_matrix[i] : pm * toMatrix(local);
    }
  }

  /// Two-bone IK of each limb towards where the source's end went (scaledPosition); the
  /// end joint keeps its transferred model rotation, under the turned start and middle joints.
  void reachLimbs() {
    IkPose pose{to.parents, tgt_local, tgt_model, mat4(1.0f)};
    for (const Limb& l : limbs) {
      const auto start = std::size_t(l.start), mid = std::size_t(l.mid), end = std::size_t(l.end);
      const vec3 s(tgt_model[start][3]), e(tgt_model[end][3]);
      const vec3 pole = vec3(tgt_model[mid][3]) - 0.5f * (s + e);  // keep the way the knee or elbow bends
      solveTwoBone(pose, l.end, scaledPosition(end, std::size_t(map.source[end])), pole);
      const std::int32_t above = to.parents[start];
      const quat parent = (above < 0 ? quat(1, 0, 0, 0) : tgt_rot[std::size_t(above)]) * tgt_local[start].rotation *
                          tgt_local[mid].rotation;
      tgt_local[end].rotation = glm::normalize(glm::conjugate(parent) * tgt_rot[end]);
      pose.apply(l.end, quat(1, 0, 0, 0));  // recompose the end and what hangs from it
    }
  }

  /// One key per mapped node at `t`.
  void appendKeys(float t) {
    for (std::size_t i = 0; i < to.size(); ++i) {
      if (!out[i]) continue;
      if (static_cast<std::int32_t>(i) == map.root) {
        out[i]->translation.times.push_back(t);
        out[i]->translation.values.push_back(tgt_local[i].translation);
      }
      quat q = tgt_local[i].rotation;
      Track<quat>& r = out[i]->rotation;
      if (!r.values.empty() && glm::dot(r.values.back(), q) < 0.0f) q = -q;
      r.times.push_back(t);
      r.values.push_back(q);
    }
  }
};

/// The limbs IK places: upper leg/arm, lower leg/arm and foot/hand of the target, each a
/// parent-child chain of mapped nodes with humanoid bones.
std::vector<Limb> limbsOf(const SkeletonData& to, const JointMap& map) {
  constexpr const char* kLimbs[][3] = {{"leftUpperLeg", "leftLowerLeg", "leftFoot"},
                                       {"rightUpperLeg", "rightLowerLeg", "rightFoot"},
                                       {"leftUpperArm", "leftLowerArm", "leftHand"},
                                       {"rightUpperArm", "rightLowerArm", "rightHand"}};
  const auto nodeOf = [&](const char* bone) {
    const auto it = std::find(map.bone.begin(), map.bone.end(), humanoidBone(bone));
    const auto i = static_cast<std::int32_t>(it - map.bone.begin());
    return it == map.bone.end() || map.source[std::size_t(i)] < 0 ? -1 : i;
  };
  std::vector<Limb> out;
  for (const auto& names : kLimbs) {
    const Limb l{nodeOf(names[0]), nodeOf(names[1]), nodeOf(names[2])};
    if (l.start >= 0 && l.mid >= 0 && l.end >= 0 && to.parents[std::size_t(l.end)] == l.mid &&
        to.parents[std::size_t(l.mid)] == l.start)
      out.push_back(l);
  }
  return out;
}

}  // namespace

std::vector<mat4> referencePose(const SkeletonData& skeleton, std::span<const SkinData* const> skins) {
  std::vector<mat4> ref(skeleton.size(), mat4(1.0f));
  std::vector<std::uint8_t> bound(skeleton.size(), 0);
  for (const SkinData* skin : skins) {
    if (!skin || skin->rigid) continue;
    for (std::size_t k = 0; k < skin->joints.size() && k < skin->inverse_bind.size(); ++k) {
      const std::int32_t node = skin->joints[k];
      if (node < 0 || static_cast<std::size_t>(node) >= skeleton.size() || bound[static_cast<std::size_t>(node)]) continue;
      ref[static_cast<std::size_t>(node)] = glm::inverse(skin->inverse_bind[k]);
      bound[static_cast<std::size_t>(node)] = 1;
    }
  }
  for (std::size_t i = 0; i < skeleton.size(); ++i) {
    if (bound[i]) continue;
    const std::int32_t p = skeleton.parents[i];
    ref[i] = (p < 0 ? mat4(1.0f) : ref[static_cast<std::size_t>(p)]) * skeleton.rest_matrix[i];
  }
  return ref;
}

std::vector<const SkinData*> skinsOf(std::span<const MeshData> meshes) {
  std::vector<const SkinData*> out;
  for (const MeshData& m : meshes) out.push_back(&m.skin);
  return out;
}

Result<ClipData> retargetClip(const ClipData& clip, const RetargetSkeleton& from, const RetargetSkeleton& to,
                              const JointMap& map, const RetargetOptions& options) {
  OSSA_TRY(checkInputs(from, to, map));
  auto bound = AnimationClip::bind(clip, *from.skeleton);
  if (!bound) return bound.error();
  Baker b{*from.skeleton, *to.skeleton, map, *bound, referenceOf(from), referenceOf(to)};
  b.hipRatio();
  const std::size_t ns = from.skeleton->size(), nt = to.skeleton->size();
  b.src_local.resize(ns);
  b.src_model.resize(ns);
  b.src_rot.resize(ns);
  b.tgt_model.resize(nt);
  b.tgt_local.resize(nt);
  if (options.ik) b.limbs = limbsOf(*to.skeleton, map);
  b.tgt_rot.resize(nt);
  ClipData result;
  result.name = clip.name;
  result.start = clip.start;
  result.end = clip.end;
  result.tracks.reserve(map.mappedCount());
  b.out.assign(nt, nullptr);
  const std::vector<float> times = keyTimes(clip);
  for (std::size_t i = 0; i < nt; ++i) {
    if (map.source[i] < 0) continue;
    JointTrack& j = result.tracks.emplace_back();
    j.node = static_cast<std::int32_t>(i);
    j.name = to.skeleton->names[i];
    // The rest translation (not on the root) and scale held at one key: with every
    // channel keyed, the clip binds as a key grid (clip.hpp), as fast as any keyed clip.
    if (static_cast<std::int32_t>(i) != map.root) j.translation = {{times.front()}, {to.skeleton->rest[i].translation}};
    j.scale = {{times.front()}, {to.skeleton->rest[i].scale}};
    b.out[i] = &j;
  }
  for (float t : times) {
    b.sourcePose(t);
    b.targetPose();
    if (!b.limbs.empty()) b.reachLimbs();
    b.appendKeys(t);
  }
  return result;
}

}  // namespace ossa::anim
