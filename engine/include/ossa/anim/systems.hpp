#pragma once
// Animation systems: free functions over World views, run once per frame in
// this order: advancePlayers, animateSkeletons, updatePalettes (and
// updateTransforms for entity placement). None allocates after the first
// frame of an entity (pose buffers are sized once, then reused).
#include <cstdint>
#include <memory>
#include <vector>

#include "ossa/anim/clip.hpp"
#include "ossa/ecs/world.hpp"
#include "ossa/scene/components.hpp"

namespace ossa {

/// Per-entity scratch of animateSkeletons (added by it on first use): the
/// pose of the clip fading out and the merged animated-joint mask.
struct PoseScratch {
  std::vector<Trs> blend;              ///< the previous clip's sampled pose
  std::vector<std::uint8_t> animated;  ///< per joint, 1 when either clip animates it
};

/// A Skeleton for `asset` in its rest pose: local = rest, model composed.
Skeleton makeSkeleton(std::shared_ptr<const SkeletonData> asset);

/// Transform::world = parent's world * T * R * S for every Transform; a
/// parent that is null, dead or has no Transform counts as a root.
void updateTransforms(World& world);

/// Advances every playing AnimationPlayer by dt wall seconds: time (and
/// previous_time) move by dt * speed through advanceTime() over the clip's
/// [start, end], looping or clamping; fade_elapsed moves by dt, and when it
/// reaches fade_duration the previous clip is dropped. Paused players keep
/// everything. A null clip keeps time 0.
void advancePlayers(World& world, float dt);

/// For each entity with AnimationPlayer and Skeleton: samples the clip (rest
/// pose when null) into Skeleton::local, crossfading from `previous` with
/// weight fade_elapsed / fade_duration (linear ramp), then composes
/// Skeleton::model (model space of the skeleton; root = identity).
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

}  // namespace ossa
