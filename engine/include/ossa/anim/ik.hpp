#pragma once
// Inverse kinematics: two-bone IK (a leg or an arm reaching a point) and aim IK (a chain of
// joints such as spine, neck and head turning an axis towards a point).
//
// The jobs read model-space matrices and write local-space rotation corrections, applied as
//   local.rotation = local.rotation * correction
// before the joint's descendants are composed again (IkPose::apply). A correction
// c for a joint whose model-space rotation is Q and which should turn by R in model space
// (about its own position) is c = Q^-1 * R * Q, since Q' = Q_parent * q_local * c = R * Q.
// Rotations are read from the model matrices with their scale divided out, so a chain under
// a non-uniform scale or shear is solved approximately. No quaternion is taken from a matrix:
// Q^-1 R Q is R with its axis seen in the joint's frame (the unit columns of its matrix); a
// weight below 1 takes a turn from identity by slerp()'s polynomial weights (the same axis,
// w times the angle; no trigonometry within 120 degrees, slerp() itself beyond); the arcs'
// inverses are their conjugates; the arcs use the lengths the solver knows (|m' - s| = a,
// |e' - m'| = b, unit axes), and the normalisations a reciprocal square root estimate
// refined by one Newton step (relative error about 2e-7).
//
// Two-bone IK (start s, middle m, end e, target t, pole p; lengths a = |m - s|, b = |e - m|):
//   dir = (t - s) / |t - s|; u = the pole's part orthogonal to dir, normalised (else the
//   middle joint's current offset from the s-t line, else any perpendicular), turned by
//   `twist` about dir;
//   d = |t - s|, softened (below) and clamped to [|a - b|, a + b];
//   cos(alpha) = (a^2 + d^2 - b^2) / (2 a d)  (law of cosines: the angle at s);
//   m' = s + a (cos(alpha) dir + sin(alpha) u), e' = s + d dir.
//   R1 = the shortest arc from (m - s) to (m' - s) turns the start joint; then
//   R2 = the shortest arc from R1 (e - m) to (e' - m') turns the middle joint (computed as
//   R1^-1 R2 R1 = the arc from (e - m) to R1^-1 (e' - m'), in the middle joint's frame). So the middle
//   joint lies in the plane (s, t, s + p), bone lengths are kept, and an unreachable target
//   gives a straight chain pointing at it. Corrections: c_start = Qs^-1 R1 Qs and
//   c_mid = Qm^-1 R1^-1 R2 R1 Qm (the middle joint turned by R1 with its parent first).
//   Soften s in (0, 1]: when r = |t - s| / (a + b) exceeds s, r becomes
//   s + (1 - s)(1 - exp((s - r) / (1 - s))), so the chain approaches full extension smoothly
//   instead of snapping straight (1: no softening).
//   `weight` w slerps each correction from identity: 0 leaves the pose as it was, bit for bit.
//
// Aim IK (joint at P with model rotation Q; forward and up axes in the joint's local space):
//   F = Q forward, D = (target - P) / |target - P|, R_aim = the shortest arc from F to D;
//   then a roll about D turns the up axis (R_aim Q up) towards `pole` (both projected on the
//   plane orthogonal to D), so a head looks at a point without tilting sideways.
//   R = R_roll R_aim (w >= 0); an angle over `max_angle` is cut to it, compared through
//   cosines (the half angle exceeds max/2 when w < cos(max/2); the cut turn keeps the axis,
//   w = cos(max/2)), then `weight` slerps from identity; c = Q^-1 R Q.
// An aim chain (AimChain): R, the tip's full turn from where it stands (its axes, no limit),
// is shared by the joints below the tip from the base up: each takes its weight's share of
// what the ones before it left of R, within its own limit (cut, then weighted, as above).
// The shares keep R's axis, so they commute, and each is seen in its joint's frame as it was
// before the others turned: one aim for all of them, no composition between them. Then the
// tip (weight 1) aims from where they put it and finishes the turn when the limits allow it.
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "ossa/assets/model_asset.hpp"
#include "ossa/core/math.hpp"
#include "ossa/core/result.hpp"
#include "ossa/ecs/entity.hpp"

namespace ossa::anim {

struct TwoBoneIKJob {
  mat4 start_joint{1.0f};   ///< model-space matrix of the start joint (thigh, upper arm)
  mat4 mid_joint{1.0f};     ///< of the middle joint (knee, elbow), a child of start
  mat4 end_joint{1.0f};     ///< of the end joint (ankle, wrist), a child of middle
  vec3 target{0.0f};        ///< model space: where the end joint should be
  vec3 pole{0.0f, 0.0f, 1.0f};  ///< model-space direction the middle joint bends towards (a knee's forward)
  float weight = 1.0f;      ///< in [0, 1]
  float soften = 1.0f;      ///< in (0, 1]; 1 = none
  float twist = 0.0f;       ///< radians about the start-to-target axis
  quat* start_correction = nullptr;  ///< out: local-space correction of the start joint
  quat* mid_correction = nullptr;    ///< out: of the middle joint
  bool* reached = nullptr;           ///< out (optional): the end joint reaches the target

  /// False on null outputs, a weight or soften out of range, non-finite input or a bone of
  /// length zero.
  bool validate() const;
  /// Writes the corrections; returns validate(). Never allocates.
  bool run() const;
};

struct AimIKJob {
  mat4 joint{1.0f};                 ///< model-space matrix of the joint to turn
  vec3 forward{0.0f, 0.0f, 1.0f};   ///< joint-local axis that should point at the target (unit)
  vec3 up{0.0f, 1.0f, 0.0f};        ///< joint-local axis kept towards `pole` (unit)
  vec3 pole{0.0f, 1.0f, 0.0f};      ///< model-space direction the up axis leans to
  vec3 target{0.0f};                ///< model space
  float weight = 1.0f;              ///< in [0, 1]
  float max_angle = 3.14159265f;    ///< radians, > 0: the largest turn
  quat* correction = nullptr;       ///< out: local-space correction

  bool validate() const;
  /// Writes `correction`; returns validate(). Never allocates.
  bool run() const;
};

/// A posed skeleton the IK edits: its local pose and model matrices (e.g. a Skeleton's).
/// apply() multiplies a correction into a joint's local rotation. When `dirty` is empty it
/// composes that joint's model matrix (model[i] = model[parent] * local_i) and its
/// descendants' at once; with `dirty` (a skeleton-sized scratch of zeros) the joint is only
/// marked, its matrix left stale: the solvers compose the few joints they read (refresh,
/// from the topmost marked joint above them), and flush() composes every stale joint and
/// every descendant of a marked joint once, after all the goals: the cost of one partial
/// local -> model instead of one per correction. So between solves, with `dirty`, read a
/// joint's matrix after refresh() of it.
/// With `original` as well (a skeleton-sized scratch, any contents), the first write of a
/// joint's model matrix saves the one before, and flush() moves each subtree with its changed
/// joint instead of composing it: for a joint c whose local pose changed,
///   D_c = model_c (composed again) * original_c^-1,
/// and each unchanged descendant i below c (and no nearer changed joint) becomes
///   model_i = D_c * (original_i if it was written, else model_i),
/// one affine product per joint with no chain from parent to child (the same pose as
/// composing, to rounding).
struct IkPose {
  std::span<const std::int32_t> parents;  ///< SkeletonData::parents (parent before child)
  std::span<Trs> local;
  std::span<mat4> model;
  mat4 root{1.0f};                        ///< parent of the roots
  std::span<std::uint8_t> dirty;          ///< optional scratch, zeros, size of parents
  std::span<mat4> original;               ///< optional scratch with `dirty`, size of parents

  void apply(std::int32_t joint, const quat& correction);
  /// Moves `joint` by `offset` (model space) through its local translation (its parent's
  /// matrix refreshed first), then, as apply(), composes it and its descendants again or,
  /// with `dirty`, marks it.
  void translate(std::int32_t joint, const vec3& offset);
  /// With `dirty`: composes the joints on the path down to `joint` below its topmost marked
  /// ancestor (from that one when stale; `joint` itself when stale): model[joint] is current.
  void refresh(std::int32_t joint);
  /// With `dirty`: composes every stale joint and every descendant of a marked joint, then
  /// clears the marks.
  void flush();
  /// The model matrix of `joint` from its parent's model matrix and its local pose (no writes).
  mat4 compose(std::int32_t joint) const;
};

/// Two-bone IK of `end`, its parent and grandparent on `pose`, the target and pole in model
/// space. Returns whether the target was reached; false also when a joint is out of range.
bool solveTwoBone(IkPose& pose, std::int32_t end, const vec3& target, const vec3& pole,
                  float weight = 1.0f, float soften = 1.0f, float twist = 0.0f);

/// An aim chain: joints from base to tip, each an ancestor of the next.
struct AimChain {
  std::span<const std::int32_t> joints;   ///< base to tip
  std::span<const float> weights;         ///< per joint in [0, 1] (the tip's usually 1)
  std::span<const float> max_angles;      ///< per joint, radians
  vec3 forward{0.0f, 0.0f, 1.0f};         ///< tip-local forward axis
  vec3 up{0.0f, 1.0f, 0.0f};              ///< tip-local up axis
  vec3 pole{0.0f, 1.0f, 0.0f};            ///< model-space up
};
/// Turns the chain's tip axis towards `target` (model space) on `pose`. False when the chain
/// is not one (a joint out of range, or not an ancestor of the next) or sizes differ.
bool solveAim(IkPose& pose, const AimChain& chain, const vec3& target);

/// The shortest rotation taking direction `from` onto `to` (identity when either is ~0;
/// half a turn about an axis orthogonal to `from` when they are opposite).
quat shortestArc(const vec3& from, const vec3& to);

/// True when every joint of `joints` (base to tip) is an ancestor of the next.
bool isChain(std::span<const std::int32_t> parents, std::span<const std::int32_t> joints);

}  // namespace ossa::anim

namespace ossa {

class World;

/// A two-bone goal: `end` (an ankle, a wrist) reaches `target` with its parent and grandparent.
struct TwoBoneGoal {
  std::int32_t end = -1;            ///< skeleton node
  vec3 target{0.0f};                ///< world space
  vec3 pole{0.0f, 0.0f, 1.0f};      ///< world-space direction the middle joint bends towards
  float weight = 1.0f;
  float soften = 1.0f;
};

/// An aim goal: the chain's tip axis turns towards `target`.
struct AimGoal {
  std::vector<std::int32_t> chain;  ///< base to tip, each an ancestor of the next
  std::vector<float> weights;       ///< per joint
  std::vector<float> max_angles;    ///< per joint, radians
  vec3 forward{0.0f, 0.0f, 1.0f};   ///< tip-local axis
  vec3 up{0.0f, 1.0f, 0.0f};        ///< tip-local axis
  vec3 target{0.0f};                ///< world space
};

/// IK goals of a character, on the entity with its Skeleton and Transform (targets in world
/// space). solveIkGoals() applies them to the animated pose every frame.
struct IkGoals {
  std::vector<TwoBoneGoal> two_bone;
  std::vector<AimGoal> aims;
};

/// The aim goal of "turn `tip` towards a point": `tip` and up to two ancestors (a head, its
/// neck and the spine below), weights 0.3, 0.5, 1 and limits 30, 40 and 60 degrees from the
/// base, the forward and up axes those of the model (+Z, +Y) seen in the tip's rest frame.
/// Errors: Errc::invalid_argument when `tip` is out of range or has no parent.
Result<AimGoal> lookAtGoal(const SkeletonData& skeleton, std::int32_t tip);

/// Foot grounding of a character (on the entity with its Skeleton and Transform): the feet
/// stand on a plane instead of the flat ground the clip was made on (the entity's own
/// y = 0). Each frame, for each ankle A (world space) at height h above that flat ground, the
/// target is the point of the plane straight above or below A, plus h along the plane's
/// normal n; the pelvis (the lowest common ancestor of the two legs) is lowered by how far
/// the lower target lies below its ankle, when it does, so that leg can reach; each leg then
/// runs two-bone IK to its target, its knee kept in its current bending plane, and each foot
/// ends at its clip orientation turned by the shortest arc from +Y to n, so the sole lies on
/// the slope as it lay on the flat ground. `weight` blends from
/// the clip's pose (0) to the grounded one (1).
struct FootIk {
  std::int32_t left = -1, right = -1;  ///< the ankle joints (each the end of a three-joint chain)
  vec3 plane_point{0.0f};              ///< world space
  vec3 plane_normal{0.0f, 1.0f, 0.0f}; ///< world space, unit, y > 0.5
  float weight = 1.0f;
};

/// The ground normal of a plane tilted by `degrees` about the Z axis (it rises along +X for a
/// positive tilt): (-sin, cos, 0).
vec3 tiltedGroundNormal(float degrees);

/// FootIk for `skeleton`: the ankles named `left` and `right`, or, when those are empty, the
/// joints whose names say foot (or ankle) and left or right in the usual spellings
/// (mixamorig:LeftFoot, foot_L, DEF-foot.L, foot_l, leftFoot). Errors: Errc::not_found when
/// a foot is not found, Errc::invalid_argument when one is not the end of a three-joint chain.
Result<FootIk> findFeet(const SkeletonData& skeleton, std::string_view left = {}, std::string_view right = {});

/// Grounds the feet of every entity with FootIk, Skeleton and Transform (see FootIk). Run
/// after updateTransforms and before solveIkGoals. Never allocates.
void solveFootIk(World& world);

/// The IK systems' per-entity scratch (added on first use): IkPose::dirty and IkPose::original.
struct IkScratch {
  std::vector<std::uint8_t> dirty;
  std::vector<mat4> original;
};

/// For each entity with IkGoals, Skeleton and Transform: each two-bone goal, then each aim
/// goal, on Skeleton::local and Skeleton::model, targets moved into model space by the
/// inverse of Transform::world. Run after animateSkeletons and updateTransforms, before
/// updatePalettes. Never allocates.
void solveIkGoals(World& world);

/// IkScratch of `e`, sized for `joints` (adds IkScratch on first use).
IkScratch& ikScratch(World& world, Entity e, std::size_t joints);

}  // namespace ossa
