#pragma once
// Animation systems: free functions over World views, run once per frame in
// this order: advancePlayers, (an animation graph that sets players directly),
// animateSkeletons (which also applies root motion to Transform), animateMorphs,
// updateTransforms, updatePalettes. None allocates after the first frame of an
// entity (pose buffers are sized once, then reused; a layer stack that grows, or
// a new additive reference, sizes them again; the layers' SoA poses, one set per
// thread shared by the entities it animates, grow with the largest stack, layers x joints).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ossa/anim/clip.hpp"
#include "ossa/anim/layers.hpp"
#include "ossa/anim/root_motion.hpp"
#include "ossa/ecs/world.hpp"
#include "ossa/scene/components.hpp"

namespace ossa {

/// Per-entity scratch of animateSkeletons (added by it on first use): the
/// pose of the clip fading out and the merged animated-joint mask; with
/// AnimationLayers or RootMotion also the layers' poses and the root-motion scratch.
struct PoseScratch {
  std::vector<Trs> blend;              ///< the previous clip's sampled pose
  std::vector<std::uint8_t> animated;  ///< per joint, 1 when some clip animates it
  std::vector<std::vector<Trs>> layer_poses;   ///< per AnimationLayers layer: its player's pose
  std::vector<std::vector<Trs>> references;    ///< per layer: its additive reference pose (cached)
  /// Per layer its additive reference pose, and the rest pose, in groups of four joints
  /// (anim::SoaTrs), as LayerBlendJob reads them.
  std::vector<std::vector<anim::SoaTrs>> soa_references;
  std::vector<anim::SoaTrs> soa_rest;
  const SkeletonData* soa_rest_of = nullptr;   ///< the skeleton soa_rest is the rest pose of
  std::vector<std::shared_ptr<const AnimationClip>> reference_clip;  ///< what references[i] was sampled from
  std::vector<float> reference_time;           ///< and at what time
  std::vector<std::vector<std::uint8_t>> delta_joints;  ///< per additive layer: AdditiveLayer::joints
  std::vector<std::uint8_t> reach;             ///< a masked layer's joints (mask > 0), for SamplingJob::joints
  std::vector<anim::OverrideLayer> overrides;  ///< the frame's LayerBlendJob inputs (capacity: layers + 1)
  std::vector<anim::AdditiveLayer> additives;
  std::vector<Trs> chain_pose;                 ///< root motion: the root chain sampled at other times
  std::vector<std::uint8_t> chain;             ///< root motion: the root joint and its ancestors
  std::string root_name;                       ///< RootMotion::joint as last resolved
  std::int32_t root_named = -1;                ///< its joint index (-1: not in the skeleton)
};

/// A Skeleton for `asset` in its rest pose: local = rest, model composed.
Skeleton makeSkeleton(std::shared_ptr<const SkeletonData> asset);

/// Transform::world = parent's world * T * R * S for every Transform; a
/// parent that is null, dead or has no Transform counts as a root.
void updateTransforms(World& world);

/// Advances every playing AnimationPlayer, and every layer's player of an
/// AnimationLayers, by dt wall seconds: time (and previous_time) move by
/// dt * speed through advanceTime() over the clip's [start, end], looping or
/// clamping, and `advanced` (`previous_advanced`) is set to the signed move
/// before wrapping (dt * speed looping, the clamped move otherwise, 0 with no
/// clip); fade_elapsed moves by dt, and when it reaches fade_duration the
/// previous clip is dropped. Paused players keep everything, `advanced`
/// included (a graph drives those). A null clip keeps time 0.
void advancePlayers(World& world, float dt);

/// For each entity with AnimationPlayer and Skeleton: samples the clip (rest
/// pose when null) into Skeleton::local, crossfading from `previous` with
/// weight fade_elapsed / fade_duration (linear ramp), then composes
/// Skeleton::model (model space of the skeleton; root = identity).
///  - With AnimationLayers and a layer of weight > 0: each layer's player is
///    sampled the same way (a masked layer only where its mask is > 0), and
///    LayerBlendJob blends the base (override, base_weight, no mask) with the
///    layers: override layers first, then additive layers, bottom to top
///    (docs/animation.md). A layer whose mask is not one per joint is skipped.
///  - With RootMotion enabled (and a Transform): each player's pose is made in
///    place and its step's motion taken (RootMotionJob, per clip its
///    root-motion joint: RootMotion::joint or the default); the deltas are
///    blended by the players' weights at their joints (crossfade weights times
///    the layer's normalised override weight; additive layers add theirs times
///    their weight), and the Transform moves by the blend: translation +=
///    rotation * (scale * D.t), rotation *= yaw(D.yaw), and world *= D, so that
///    world is right before updateTransforms runs again. The `advanced` and
///    `previous_advanced` of every player used are then set to 0 (consumed),
///    so a paused player does not move the entity again.
/// Without both components (or with every layer at weight 0 and no
/// RootMotion) the result is exactly the base alone, float for float.
void animateSkeletons(World& world);

/// For each entity with AnimationPlayer and MorphWeights: weights = defaults,
/// then the clip's weight tracks at player.time, crossfaded from `previous`
/// with the same weight as animateSkeletons (a channel one clip does not
/// animate reads its default there), then the overrides. Never allocates.
void animateMorphs(World& world);

/// MorphWeights for a model's channels (all at their defaults, none overridden).
MorphWeights makeMorphWeights(const std::vector<MorphChannel>& channels);

/// For each SkinnedMesh: palette from the Skeleton of mesh.skeleton (skipped
/// when that entity has no Skeleton or the mesh has no data); with
/// SkinningMethod::dual_quaternion also dq_palette, dq_scale and dq_scaled
/// (DualQuatPaletteJob).
void updatePalettes(World& world);

/// Starts `clip` from its start (its end when speed < 0) and sets playing. With
/// fade_seconds > 0 and a current clip, that clip becomes `previous` and fades
/// out over fade_seconds (a fade in progress is cut); else it switches at once.
void play(AnimationPlayer& player, std::shared_ptr<const AnimationClip> clip, float fade_seconds);

/// Appends a layer playing `clip` from its start (looping, speed 1) with `weight` and
/// `mode`; returns it (the reference of an element of layers.layers: valid until the
/// stack changes). Set its mask with anim::buildJointMask.
AnimationLayer& addLayer(AnimationLayers& layers, std::shared_ptr<const AnimationClip> clip, float weight,
                         LayerMode mode = LayerMode::override);

}  // namespace ossa
