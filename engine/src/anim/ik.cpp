#include "ossa/anim/ik.hpp"

#include <algorithm>
#include <cmath>

#include "ossa/ecs/world.hpp"
#include "ossa/scene/components.hpp"

namespace ossa::anim {
namespace {

constexpr float kEpsilon = 1e-8f;

bool finite(const vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(const mat4& m) {
  for (int c = 0; c < 4; ++c)
    if (!finite(vec3(m[c])) || !std::isfinite(m[c][3])) return false;
  return true;
}

vec3 position(const mat4& m) { return vec3(m[3]); }

/// The rotation of a model matrix with its scale divided out.
quat rotationOf(const mat4& m) {
  mat3 r(m);
  for (int c = 0; c < 3; ++c) {
    const float len = glm::length(r[c]);
    if (len > kEpsilon) r[c] /= len;
  }
  return glm::normalize(glm::quat_cast(r));
}


/// `q` taken from identity by `w` in [0, 1] along the shortest arc.
quat fromIdentity(const quat& q, float w) {
  if (w >= 1.0f) return q;
  const quat h = q.w < 0.0f ? -q : q;
  return glm::normalize(glm::slerp(quat(1.0f, 0.0f, 0.0f, 0.0f), h, w));
}

/// The angle of rotation `q`, in [0, pi].
float angleOf(const quat& q) { return 2.0f * std::acos(std::min(std::abs(q.w), 1.0f)); }

/// Some unit vector orthogonal to unit `v`.
vec3 anyPerpendicular(const vec3& v) {
  const vec3 a = std::abs(v.x) < 0.9f ? vec3(1.0f, 0.0f, 0.0f) : vec3(0.0f, 1.0f, 0.0f);
  return glm::normalize(glm::cross(v, a));
}

/// The unit part of `v` orthogonal to unit `dir`, or zero when there is none.
vec3 orthogonalPart(const vec3& v, const vec3& dir) {
  const vec3 o = v - glm::dot(v, dir) * dir;
  const float len = glm::length(o);
  return len > 1e-6f * std::max(glm::length(v), 1.0f) ? o / len : vec3(0.0f);
}

/// d = |t - s| softened by `soften` over the chain length `reach`.
float softened(float d, float reach, float soften) {
  const float r = d / reach;
  if (soften >= 1.0f || r <= soften) return d;
  return reach * (soften + (1.0f - soften) * (1.0f - std::exp((soften - r) / (1.0f - soften))));
}

/// The plane direction of the bend: the pole (else the middle joint's offset) orthogonal to dir.
vec3 bendDirection(const TwoBoneIKJob& j, const vec3& dir, const vec3& s, const vec3& m) {
  vec3 u = orthogonalPart(j.pole, dir);
  if (u == vec3(0.0f)) u = orthogonalPart(m - s, dir);
  if (u == vec3(0.0f)) u = anyPerpendicular(dir);
  return j.twist != 0.0f ? glm::angleAxis(j.twist, dir) * u : u;
}

}  // namespace

quat shortestArc(const vec3& from, const vec3& to) {
  const float lf = glm::length(from), lt = glm::length(to);
  if (lf < kEpsilon || lt < kEpsilon) return quat(1.0f, 0.0f, 0.0f, 0.0f);
  const vec3 f = from / lf, t = to / lt;
  const float c = glm::dot(f, t);
  if (c < -1.0f + 1e-6f) {  // opposite: half a turn about any axis orthogonal to f
    vec3 axis = glm::cross(f, vec3(1.0f, 0.0f, 0.0f));
    if (glm::dot(axis, axis) < 1e-6f) axis = glm::cross(f, vec3(0.0f, 1.0f, 0.0f));
    return glm::angleAxis(3.14159265f, glm::normalize(axis));
  }
  const vec3 axis = glm::cross(f, t);
  return glm::normalize(quat(1.0f + c, axis.x, axis.y, axis.z));
}

bool TwoBoneIKJob::validate() const {
  if (!start_correction || !mid_correction) return false;
  if (!(weight >= 0.0f && weight <= 1.0f) || !(soften > 0.0f && soften <= 1.0f) || !std::isfinite(twist)) return false;
  if (!finite(start_joint) || !finite(mid_joint) || !finite(end_joint) || !finite(target) || !finite(pole)) return false;
  return glm::length(position(mid_joint) - position(start_joint)) > kEpsilon &&
         glm::length(position(end_joint) - position(mid_joint)) > kEpsilon;
}

bool TwoBoneIKJob::run() const {
  if (!validate()) return false;
  const quat identity(1.0f, 0.0f, 0.0f, 0.0f);
  const vec3 s = position(start_joint), m = position(mid_joint), e = position(end_joint);
  const float a = glm::length(m - s), b = glm::length(e - m);
  const vec3 to_target = target - s;
  const float dist = glm::length(to_target);
  const vec3 dir = dist > kEpsilon ? to_target / dist : glm::normalize(e - s + vec3(0.0f, kEpsilon, 0.0f));
  const float lo = std::abs(a - b), hi = a + b;
  const float d = std::clamp(softened(dist, hi, soften), lo, hi);
  if (reached) *reached = dist >= lo - 1e-6f * hi && dist <= hi * (1.0f + 1e-6f) && d == dist;
  if (weight <= 0.0f) {
    *start_correction = *mid_correction = identity;
    return true;
  }
  const vec3 u = bendDirection(*this, dir, s, m);
  const float cos_a = d > kEpsilon ? std::clamp((a * a + d * d - b * b) / (2.0f * a * d), -1.0f, 1.0f) : 0.0f;
  const float sin_a = std::sqrt(std::max(0.0f, 1.0f - cos_a * cos_a));
  const vec3 m2 = s + a * (cos_a * dir + sin_a * u);
  const vec3 e2 = s + d * dir;
  const quat r1 = shortestArc(m - s, m2 - s);
  const quat r2 = shortestArc(r1 * (e - m), e2 - m2);
  const quat qs = rotationOf(start_joint), qm = rotationOf(mid_joint);
  *start_correction = fromIdentity(glm::normalize(glm::inverse(qs) * r1 * qs), weight);
  *mid_correction = fromIdentity(glm::normalize(glm::inverse(qm) * glm::inverse(r1) * r2 * r1 * qm), weight);
  return true;
}

bool AimIKJob::validate() const {
  if (!correction || !(weight >= 0.0f && weight <= 1.0f) || !(max_angle > 0.0f)) return false;
  if (!finite(joint) || !finite(forward) || !finite(up) || !finite(pole) || !finite(target)) return false;
  return glm::length(forward) > kEpsilon;
}

bool AimIKJob::run() const {
  if (!validate()) return false;
  const quat identity(1.0f, 0.0f, 0.0f, 0.0f);
  const vec3 to_target = target - position(joint);
  if (weight <= 0.0f || glm::length(to_target) < kEpsilon) {
    *correction = identity;
    return true;
  }
  const quat q = rotationOf(joint);
  const vec3 d = glm::normalize(to_target);
  const quat aim = shortestArc(q * forward, d);
  // Roll about d: the up axis (after the aim) towards the pole, both seen across d.
  const vec3 up_now = orthogonalPart(aim * (q * up), d), up_want = orthogonalPart(pole, d);
  const quat roll = (up_now == vec3(0.0f) || up_want == vec3(0.0f)) ? identity : shortestArc(up_now, up_want);
  quat r = glm::normalize(roll * aim);
  const float angle = angleOf(r);
  if (angle > max_angle) r = fromIdentity(r, max_angle / angle);
  *correction = fromIdentity(glm::normalize(glm::inverse(q) * r * q), weight);
  return true;
}

mat4 IkPose::compose(std::int32_t joint) const {
  const std::int32_t p = parents[static_cast<std::size_t>(joint)];
  const mat4 parent = p < 0 ? root : model[static_cast<std::size_t>(p)];
  return parent * toMatrix(local[static_cast<std::size_t>(joint)]);
}

namespace {
/// Composes `joint`'s model matrix and every descendant's again (they come after it).
void recompose(IkPose& pose, std::int32_t joint) {
  const auto j = static_cast<std::size_t>(joint);
  pose.model[j] = pose.compose(joint);
  for (std::size_t i = j + 1; i < pose.parents.size(); ++i) {
    std::int32_t p = pose.parents[i];
    while (p > joint) p = pose.parents[static_cast<std::size_t>(p)];
    if (p == joint) pose.model[i] = pose.compose(static_cast<std::int32_t>(i));
  }
}

/// `joint` composed again: with marks, it alone (and marked); else its subtree.
void changed(IkPose& pose, std::int32_t joint) {
  if (pose.dirty.empty()) return recompose(pose, joint);
  pose.model[static_cast<std::size_t>(joint)] = pose.compose(joint);
  pose.dirty[static_cast<std::size_t>(joint)] = 1;
}
}  // namespace

void IkPose::apply(std::int32_t joint, const quat& correction) {
  const auto j = static_cast<std::size_t>(joint);
  local[j].rotation = glm::normalize(local[j].rotation * correction);
  changed(*this, joint);
}

void IkPose::translate(std::int32_t joint, const vec3& offset) {
  const auto j = static_cast<std::size_t>(joint);
  const std::int32_t p = parents[j];
  const mat4 parent = p < 0 ? root : model[static_cast<std::size_t>(p)];
  local[j].translation += glm::inverse(mat3(parent)) * offset;
  changed(*this, joint);
}

void IkPose::refresh(std::int32_t joint) {
  if (dirty.empty()) return;
  std::int32_t path[64];
  int count = 0, top = -1;  // the path from `joint` up; compose below the topmost marked joint
  for (std::int32_t j = joint; j >= 0 && count < 64; j = parents[static_cast<std::size_t>(j)]) {
    path[count] = j;
    if (dirty[static_cast<std::size_t>(j)] && j != joint) top = count;
    ++count;
  }
  if (count == 64) {  // deeper than the path holds: compose every marked subtree now
    flush();
    return;
  }
  for (int k = top - 1; k >= 0; --k) model[static_cast<std::size_t>(path[k])] = compose(path[k]);
}

void IkPose::flush() {
  if (dirty.empty()) return;
  for (std::size_t i = 0; i < parents.size(); ++i) {
    const std::int32_t p = parents[i];
    if (p >= 0 && dirty[static_cast<std::size_t>(p)]) {
      model[i] = compose(static_cast<std::int32_t>(i));
      dirty[i] = 1;
    }
  }
  std::fill(dirty.begin(), dirty.end(), std::uint8_t{0});
}

bool solveTwoBone(IkPose& pose, std::int32_t end, const vec3& target, const vec3& pole, float weight, float soften,
                  float twist) {
  const auto n = static_cast<std::int32_t>(pose.parents.size());
  if (end < 0 || end >= n || pose.local.size() != pose.parents.size() || pose.model.size() != pose.parents.size()) return false;
  const std::int32_t mid = pose.parents[static_cast<std::size_t>(end)];
  const std::int32_t start = mid < 0 ? -1 : pose.parents[static_cast<std::size_t>(mid)];
  if (start < 0) return false;
  pose.refresh(end);
  quat cs, cm;
  bool reached = false;
  TwoBoneIKJob job;
  job.start_joint = pose.model[static_cast<std::size_t>(start)];
  job.mid_joint = pose.model[static_cast<std::size_t>(mid)];
  job.end_joint = pose.model[static_cast<std::size_t>(end)];
  job.target = target;
  job.pole = pole;
  job.weight = weight;
  job.soften = soften;
  job.twist = twist;
  job.start_correction = &cs;
  job.mid_correction = &cm;
  job.reached = &reached;
  if (!job.run()) return false;
  if (weight <= 0.0f) return reached;  // the pose stays as it was, bit for bit
  pose.apply(start, cs);
  pose.apply(mid, cm);
  pose.refresh(end);
  return reached;
}

bool isChain(std::span<const std::int32_t> parents, std::span<const std::int32_t> joints) {
  const auto n = static_cast<std::int32_t>(parents.size());
  for (std::size_t k = 0; k < joints.size(); ++k) {
    if (joints[k] < 0 || joints[k] >= n) return false;
    if (k == 0) continue;
    std::int32_t p = parents[static_cast<std::size_t>(joints[k])];
    while (p >= 0 && p != joints[k - 1]) p = parents[static_cast<std::size_t>(p)];
    if (p != joints[k - 1]) return false;
  }
  return !joints.empty();
}

bool solveAim(IkPose& pose, const AimChain& chain, const vec3& target) {
  const std::size_t n = chain.joints.size();
  if (chain.weights.size() != n || chain.max_angles.size() != n || !isChain(pose.parents, chain.joints)) return false;
  const std::int32_t tip = chain.joints[n - 1];
  for (std::size_t k = 0; k < n; ++k) {
    const std::int32_t j = chain.joints[k];
    pose.refresh(tip);  // the path down to the tip passes through j
    // The tip's axes seen in joint j's frame: q_j^-1 * q_tip * axis.
    const quat qj = rotationOf(pose.model[static_cast<std::size_t>(j)]);
    const quat to_j = glm::inverse(qj) * rotationOf(pose.model[static_cast<std::size_t>(tip)]);
    quat c;
    AimIKJob job;
    job.joint = pose.model[static_cast<std::size_t>(j)];
    job.forward = to_j * chain.forward;
    job.up = to_j * chain.up;
    job.pole = chain.pole;
    job.target = target;
    job.weight = chain.weights[k];
    job.max_angle = chain.max_angles[k];
    job.correction = &c;
    if (!job.run()) return false;
    if (job.weight > 0.0f) pose.apply(j, c);
  }
  pose.refresh(tip);
  return true;
}

}  // namespace ossa::anim

namespace ossa {

Result<AimGoal> lookAtGoal(const SkeletonData& skeleton, std::int32_t tip) {
  const auto n = static_cast<std::int32_t>(skeleton.size());
  if (tip < 0 || tip >= n || skeleton.parents[static_cast<std::size_t>(tip)] < 0)
    return makeError(Errc::invalid_argument, "a look-at needs a joint with a parent");
  AimGoal g;
  std::int32_t j = tip;
  for (int k = 0; k < 3 && j >= 0; ++k, j = skeleton.parents[static_cast<std::size_t>(j)]) g.chain.insert(g.chain.begin(), j);
  static constexpr float kWeights[3] = {0.3f, 0.5f, 1.0f}, kLimits[3] = {30.0f, 40.0f, 60.0f};
  const std::size_t first = 3 - g.chain.size();
  for (std::size_t k = 0; k < g.chain.size(); ++k) {
    g.weights.push_back(kWeights[first + k]);
    g.max_angles.push_back(glm::radians(kLimits[first + k]));
  }
  // The tip's rest rotation in model space, from the rest pose of its ancestors.
  quat rest(1.0f, 0.0f, 0.0f, 0.0f);
  for (std::int32_t a = tip; a >= 0; a = skeleton.parents[static_cast<std::size_t>(a)])
    rest = skeleton.rest[static_cast<std::size_t>(a)].rotation * rest;
  const quat inv = glm::inverse(glm::normalize(rest));
  g.forward = glm::normalize(inv * vec3(0.0f, 0.0f, 1.0f));
  g.up = glm::normalize(inv * vec3(0.0f, 1.0f, 0.0f));
  return g;
}

std::span<std::uint8_t> ikScratch(World& world, Entity e, std::size_t joints) {
  IkScratch* s = world.try_get<IkScratch>(e);
  if (!s) s = &world.add<IkScratch>(e);  // a type the views do not iterate: allowed (ecs/world.hpp)
  if (s->dirty.size() != joints) s->dirty.assign(joints, 0);
  return s->dirty;
}

void solveIkGoals(World& world) {
  for (auto [e, goals, skel, transform] : world.view<const IkGoals, Skeleton, const Transform>()) {
    if (!skel.asset || skel.local.size() != skel.asset->size() || skel.model.size() != skel.asset->size()) continue;
    const mat4 to_model = glm::inverse(transform.world);
    anim::IkPose pose{skel.asset->parents, skel.local, skel.model, mat4(1.0f), ikScratch(world, e, skel.asset->size())};
    for (const TwoBoneGoal& g : goals.two_bone)
      anim::solveTwoBone(pose, g.end, vec3(to_model * vec4(g.target, 1.0f)), mat3(to_model) * g.pole, g.weight, g.soften);
    for (const AimGoal& g : goals.aims) {
      anim::AimChain chain{g.chain, g.weights, g.max_angles, g.forward, g.up, mat3(to_model) * vec3(0.0f, 1.0f, 0.0f)};
      anim::solveAim(pose, chain, vec3(to_model * vec4(g.target, 1.0f)));
    }
    pose.flush();
  }
}

}  // namespace ossa
