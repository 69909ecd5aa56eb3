#pragma once
// Playing an AnimGraph on an entity: the AnimGraphInstance component and the
// system that drives the entity's AnimationPlayer and AnimationLayers from it.
//
// Frame order: advancePlayers, updateAnimGraphs, animateSkeletons. The graph
// owns the entity's AnimationPlayer and AnimationLayers: it writes every field
// the blend reads (clip, time, advanced, loop, weights, modes, masks) with
// playing = false, so advancePlayers leaves them alone whichever runs first.
//
// State machine, once per updateAnimGraphs:
//  1. A running transition moves by dt; at its duration the target becomes the
//     current state and the transition ends.
//  2. The current state's motions advance (anim_graph.hpp: one phase per
//     motion); during a transition the target's advance too.
//  3. With no transition running, the first transition in file order whose
//     source is the current state (or any state but its target, "*"), whose
//     conditions all hold, and, with at_end, whose source's base motion reached
//     or wrapped its end in step 2, starts: the target's phases start at 0, or
//     with sync all at the source's base phase. A duration of 0 switches at once.
//  4. Slots: each clip of the current state has weight (1 - f) x its blend
//     weight (x its layer's weight), each of the target's f x the same, with
//     f = elapsed / duration. The first clip of the current state's base motion
//     goes to the AnimationPlayer (AnimationLayers::base_weight = its weight),
//     then the rest of the base motions (current, then target: override, no
//     mask), then the layers (current, then target). Unused layers get weight 0
//     and no clip. Override weights over the base motions of both states sum to 1.
// Transitions do not fire while one is running (no interruption).
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "ossa/anim/anim_graph.hpp"
#include "ossa/ecs/world.hpp"
#include "ossa/scene/components.hpp"

namespace ossa {

/// An entity's graph and where it is in it (on the entity with AnimationPlayer).
struct AnimGraphInstance {
  std::shared_ptr<const AnimGraph> graph;  ///< null: the system skips the entity
  std::vector<float> parameters;           ///< per AnimGraph::parameters, within its range
  std::int32_t state = 0;                  ///< current state (the source while a transition runs)
  std::int32_t target = -1;                ///< state being faded in; -1 = no transition
  std::int32_t transition = -1;            ///< index of the running transition, -1 = none
  float transition_elapsed = 0.0f;         ///< seconds since it began
  std::vector<float> phases;               ///< per motion (GraphState::phase_offset + 0 base, 1.. layers), in [0, 1]
  std::vector<float> steps;                ///< per motion: the phase it moved in the last update, unwrapped
  bool ended = false;                      ///< the current state's base motion reached or wrapped its end last update
};

/// An instance at the graph's initial state, parameters at their defaults, phases 0.
AnimGraphInstance makeAnimGraphInstance(std::shared_ptr<const AnimGraph> graph);

/// Swaps in `graph` (a hot reload): parameters keep their values where the new
/// graph has one of the same name (clamped to its range), else take its
/// default; the current state is kept by name with its base phase (else the
/// initial state at 0); a running transition is dropped. Null is ignored.
void replaceAnimGraph(AnimGraphInstance& instance, std::shared_ptr<const AnimGraph> graph);

/// Sets parameter `name` to `value` clamped to its range. False (nothing
/// changed) when the graph has no such parameter or value is NaN.
bool setParameter(AnimGraphInstance& instance, std::string_view name, float value);
/// The value of parameter `name`; `fallback` when there is none.
float parameter(const AnimGraphInstance& instance, std::string_view name, float fallback = 0.0f);

/// For the HUD: the current state's name ("" without a graph), the target's
/// ("" when no transition runs) and the transition's progress f in [0, 1] (0 when none).
std::string_view currentStateName(const AnimGraphInstance& instance);
std::string_view targetStateName(const AnimGraphInstance& instance);
float transitionProgress(const AnimGraphInstance& instance);

/// Steps 1-3 above for one instance. Never allocates.
void advanceAnimGraph(AnimGraphInstance& instance, float dt);
/// Step 4: writes `player` and `layers` (layers.layers resized to slot_count - 1
/// when it differs: the only allocation, on the first frame or after a reload).
void writeAnimGraph(const AnimGraphInstance& instance, AnimationPlayer& player, AnimationLayers& layers);

/// For each entity with AnimGraphInstance and AnimationPlayer: advanceAnimGraph
/// then writeAnimGraph (adds AnimationLayers on first use).
void updateAnimGraphs(World& world, float dt);

}  // namespace ossa
