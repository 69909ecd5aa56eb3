// Foot grounding (anim/ik.hpp, FootIk): feet on a plane, the pelvis lowered when a leg cannot reach.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>
#include <tuple>

#include "ossa/anim/ik.hpp"
#include "ossa/ecs/world.hpp"
#include "ossa/scene/components.hpp"

namespace ossa {
namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

/// Whether a lowercase joint name says `side` ('l' or 'r'): "left"/"right" anywhere, or an
/// "l"/"r" set off by '_', '.', ':' or '-' at either end.
bool saysSide(const std::string& n, char side) {
  if (n.find(side == 'l' ? "left" : "right") != std::string::npos) return true;
  const auto sep = [](char c) { return c == '_' || c == '.' || c == ':' || c == '-' || c == ' '; };
  const std::size_t k = n.size();
  return (k >= 2 && n[k - 1] == side && sep(n[k - 2])) || (k >= 2 && n[0] == side && sep(n[1]));
}

/// The joint named `name`, or the first whose name says foot (else ankle) on `side`.
std::int32_t findFoot(const SkeletonData& s, std::string_view name, char side) {
  if (!name.empty()) return s.find(name);
  for (const char* word : {"foot", "ankle"})
    for (std::size_t i = 0; i < s.size(); ++i) {
      const std::string n = lower(s.names[i]);
      if (n.find(word) != std::string::npos && saysSide(n, side)) return static_cast<std::int32_t>(i);
    }
  return -1;
}

std::int32_t grandparent(const SkeletonData& s, std::int32_t j) {
  const std::int32_t p = s.parents[static_cast<std::size_t>(j)];
  return p < 0 ? -1 : s.parents[static_cast<std::size_t>(p)];
}

/// The lowest common ancestor of a and b (-1: none).
std::int32_t commonAncestor(std::span<const std::int32_t> parents, std::int32_t a, std::int32_t b) {
  while (a >= 0 && b >= 0 && a != b) {
    if (a > b) a = parents[static_cast<std::size_t>(a)];
    else b = parents[static_cast<std::size_t>(b)];
  }
  return a == b ? a : -1;
}

/// Where ankle `a` (world) should be: on the plane above or below it, lifted by its height
/// over the entity's flat ground along the plane's normal.
vec3 groundedAnkle(const FootIk& f, const vec3& a, float flat_y) {
  const vec3 n = f.plane_normal, p = f.plane_point;
  const float plane_y = p.y - (n.x * (a.x - p.x) + n.z * (a.z - p.z)) / n.y;
  return vec3(a.x, plane_y, a.z) + n * (a.y - flat_y);
}

/// One character: pelvis, legs, then feet (see FootIk).
void ground(const FootIk& f, Skeleton& skel, const mat4& world, IkScratch& scratch) {
  const SkeletonData& s = *skel.asset;
  anim::IkPose pose{s.parents, skel.local, skel.model, mat4(1.0f), scratch.dirty, scratch.original};
  const mat4 to_model = glm::inverse(world);
  const float flat_y = world[3].y;
  const std::int32_t feet[2] = {f.left, f.right};
  vec3 target[2];
  float drop = 0.0f;
  for (int k = 0; k < 2; ++k) {
    const vec3 a = vec3(world * skel.model[static_cast<std::size_t>(feet[k])][3]);
    target[k] = glm::mix(a, groundedAnkle(f, a, flat_y), f.weight);
    drop = std::min(drop, target[k].y - a.y);
  }
  const std::int32_t pelvis = commonAncestor(s.parents, grandparent(s, f.left), grandparent(s, f.right));
  if (pelvis >= 0 && drop < 0.0f) pose.translate(pelvis, mat3(to_model) * vec3(0.0f, drop, 0.0f));
  const vec3 n_model = glm::normalize(mat3(to_model) * f.plane_normal);
  const quat tilt = anim::shortestArc(vec3(0.0f, 1.0f, 0.0f), n_model);
  quat foot[2];  // each foot's model rotation as the clip has it, before the legs move
  for (int k = 0; k < 2; ++k) foot[k] = glm::normalize(glm::quat_cast(mat3(skel.model[static_cast<std::size_t>(feet[k])])));
  for (int k = 0; k < 2; ++k) {
    const auto end = static_cast<std::size_t>(feet[k]);
    const auto mid = static_cast<std::size_t>(s.parents[end]);
    const auto start = static_cast<std::size_t>(s.parents[mid]);
    pose.refresh(feet[k]);  // the pelvis may have moved
    // The knee's current bend: its offset from the hip-ankle line.
    const vec3 pole = vec3(skel.model[mid][3]) - 0.5f * (vec3(skel.model[start][3]) + vec3(skel.model[end][3]));
    anim::solveTwoBone(pose, feet[k], vec3(to_model * vec4(target[k], 1.0f)), pole);
    pose.refresh(feet[k]);  // the solved leg, composed again
    // The foot ends at tilt * its clip rotation: c = Q_now^-1 * tilt^w * Q_clip.
    const quat now = glm::normalize(glm::quat_cast(mat3(skel.model[end])));
    const quat turn = glm::slerp(quat(1.0f, 0.0f, 0.0f, 0.0f), tilt, f.weight);
    pose.apply(feet[k], glm::normalize(glm::inverse(now) * turn * foot[k]));
  }
  pose.flush();
}

}  // namespace

vec3 tiltedGroundNormal(float degrees) {
  const float t = glm::radians(degrees);
  return vec3(-std::sin(t), std::cos(t), 0.0f);
}

Result<FootIk> findFeet(const SkeletonData& skeleton, std::string_view left, std::string_view right) {
  FootIk f;
  f.left = findFoot(skeleton, left, 'l');
  f.right = findFoot(skeleton, right, 'r');
  for (const auto& [j, side, name] : {std::tuple{f.left, "left", left}, std::tuple{f.right, "right", right}}) {
    const std::string what = name.empty() ? std::string("no ") + side + " foot joint (a name with foot or ankle and " + side + ")"
                                          : "no joint named '" + std::string(name) + "'";
    if (j < 0) return makeError(Errc::not_found, "foot IK: the skeleton has " + what);
    if (grandparent(skeleton, j) < 0)
      return makeError(Errc::invalid_argument, "foot IK: '" + skeleton.names[static_cast<std::size_t>(j)] +
                                                   "' is not the end of a chain of three joints");
  }
  if (f.left == f.right) return makeError(Errc::invalid_argument, "foot IK: the left and right foot are the same joint");
  return f;
}

void solveFootIk(World& world) {
  for (auto [e, f, skel, transform] : world.view<const FootIk, Skeleton, const Transform>()) {
    if (!skel.asset || skel.model.size() != skel.asset->size() || skel.local.size() != skel.asset->size()) continue;
    const auto n = static_cast<std::int32_t>(skel.asset->size());
    if (f.left < 0 || f.right < 0 || f.left >= n || f.right >= n || !(f.weight > 0.0f) || !(f.plane_normal.y > 0.5f)) continue;
    ground(f, skel, transform.world, ikScratch(world, e, skel.asset->size()));
  }
}

}  // namespace ossa
