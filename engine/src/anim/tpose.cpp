#include "ossa/anim/tpose.hpp"

#include <glm/gtx/quaternion.hpp>

#include "ossa/anim/humanoid.hpp"

namespace ossa::anim {
namespace {

/// A limb segment of the T-pose: the bone `from`, turned so that the way to `to` points along `dir`.
struct Segment {
  const char* from;
  const char* to;
  vec3 dir;
};
constexpr Segment kSegments[] = {
    {"leftUpperArm", "leftLowerArm", {1, 0, 0}},   {"leftLowerArm", "leftHand", {1, 0, 0}},
    {"rightUpperArm", "rightLowerArm", {-1, 0, 0}}, {"rightLowerArm", "rightHand", {-1, 0, 0}},
    {"leftUpperLeg", "leftLowerLeg", {0, -1, 0}},  {"leftLowerLeg", "leftFoot", {0, -1, 0}},
    {"rightUpperLeg", "rightLowerLeg", {0, -1, 0}}, {"rightLowerLeg", "rightFoot", {0, -1, 0}},
};

}  // namespace

std::vector<mat4> tposeReference(const SkeletonData& skeleton, std::span<const mat4> reference,
                                 std::span<const std::int32_t> bones) {
  std::vector<mat4> out(reference.begin(), reference.end());
  const std::size_t n = skeleton.size();
  if (reference.size() != n || bones.size() != n) return out;
  std::vector<std::int32_t> node_of(humanoidBones().size(), -1);
  for (std::size_t i = 0; i < n; ++i)
    if (bones[i] >= 0 && static_cast<std::size_t>(bones[i]) < node_of.size() && node_of[std::size_t(bones[i])] < 0)
      node_of[std::size_t(bones[i])] = static_cast<std::int32_t>(i);
  std::vector<std::int32_t> end(n, -1);
  std::vector<vec3> dir(n);
  for (const Segment& s : kSegments) {
    const std::int32_t a = node_of[std::size_t(humanoidBone(s.from))], e = node_of[std::size_t(humanoidBone(s.to))];
    if (a < 0 || e < 0) continue;
    end[std::size_t(a)] = e;
    dir[std::size_t(a)] = s.dir;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t p = skeleton.parents[i];
    if (p >= 0) out[i] = out[std::size_t(p)] * (glm::inverse(reference[std::size_t(p)]) * reference[i]);
    if (end[i] < 0) continue;
    // Where the segment's end is now: it moves with this bone.
    const vec3 at(out[i][3]);
    const vec3 e(out[i] * glm::inverse(reference[i]) * reference[std::size_t(end[i])][3]);
    if (glm::length(e - at) < 1e-8f) continue;
    const quat q = glm::rotation(glm::normalize(e - at), dir[i]);
    out[i] = glm::translate(mat4(1.0f), at) * glm::mat4_cast(q) * glm::translate(mat4(1.0f), -at) * out[i];
  }
  return out;
}

}  // namespace ossa::anim
