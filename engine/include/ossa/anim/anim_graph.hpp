#pragma once
// AnimGraph: an animation graph as plain, immutable data — parameters, states
// (a clip, a 1-D or 2-D blend space, each with optional layers above it) and
// the transitions between them. anim_graph_json.hpp reads one from JSON;
// anim_graph_system.hpp plays one on an entity. docs/animation.md ("Animation
// graphs") has the JSON schema and the rules.
//
// A motion is what a state or a layer plays: one clip, or a blend space whose
// points are clips. It keeps one normalised phase u in [0, 1). Each frame, with
// the points' weights w_i (blend_space.hpp), clip durations d_i and rates r_i:
//   D = sum_i w_i d_i / r_i           the blended cycle length, seconds
//   u += dt / D                       (wraps when looping, else stops at 1)
//   time_i = start_i + u d_i          every point at the same phase (phase sync)
//   advanced_i = du d_i               clip seconds moved this frame, unwrapped
// so clips of different lengths keep their foot contacts together and moving
// the parameter never makes a clip's time jump.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "ossa/anim/blend_space.hpp"
#include "ossa/anim/clip.hpp"
#include "ossa/core/result.hpp"
#include "ossa/scene/components.hpp"

namespace ossa {

/// Most clips an entity plays at once: its AnimationPlayer and 8 AnimationLayers.
inline constexpr std::size_t kMaxGraphSlots = 9;
/// Limits the reader enforces (absurd counts are errors, not allocations).
inline constexpr std::size_t kMaxGraphParameters = 64, kMaxGraphStates = 256, kMaxGraphTransitions = 1024,
                             kMaxBlendPoints = 64, kMaxStateLayers = 8, kMaxConditions = 16;

/// A value the graph reads, set from code or a HUD slider; always within [min, max].
struct GraphParameter {
  std::string name;
  float min = 0.0f;            ///< lower end of the slider
  float max = 1.0f;            ///< upper end, > min
  float default_value = 0.0f;  ///< value of a new instance, in [min, max]
};

/// What a motion blends.
enum class MotionKind : std::uint8_t { clip, blend1d, blend2d };

/// One clip of a motion, at its place in the blend space.
struct BlendPoint {
  std::shared_ptr<const AnimationClip> clip;  ///< never null
  vec2 at{0.0f};                              ///< position (1-D: x only)
  float rate = 1.0f;                          ///< playback rate of the clip, > 0 (a run made from a walk at 1.6)
};

/// A clip or a blend space, with its own phase.
struct GraphMotion {
  MotionKind kind = MotionKind::clip;
  std::array<std::int32_t, 2> parameters{-1, -1};  ///< blend axes (index into AnimGraph::parameters)
  std::vector<BlendPoint> points;                  ///< clip: one; blend1d: increasing at.x; blend2d: distinct
  std::vector<anim::BlendTriangle> triangles;      ///< blend2d: counter-clockwise (finalize fills when empty)
  vec2 scale{1.0f};                                ///< blend2d: anim::axisScale(points) (finalize fills)
  bool loop = true;                                ///< false: the phase stops at 1 (the clips' ends)
};

/// A layer above a state's motion (an AnimationLayer while the state plays).
struct GraphLayer {
  GraphMotion motion;
  float weight = 1.0f;                  ///< in [0, 1]
  std::int32_t weight_parameter = -1;   ///< >= 0: weight *= that parameter, clamped to [0, 1]
  LayerMode mode = LayerMode::override;
  std::vector<float> mask;              ///< per skeleton joint in [0, 1]; empty = every joint
};

/// A node of the state machine.
struct GraphState {
  std::string name;
  GraphMotion motion;               ///< the base (override, no mask)
  std::vector<GraphLayer> layers;   ///< bottom to top
  std::uint32_t phase_offset = 0;   ///< index of motion's phase in AnimGraphInstance::phases (finalize fills)
};

/// How a condition compares a parameter with its value.
enum class CompareOp : std::uint8_t { greater, less, greater_equal, less_equal, equal, not_equal };

struct GraphCondition {
  std::int32_t parameter = 0;
  CompareOp op = CompareOp::greater;
  float value = 0.0f;
};

/// An edge of the state machine: fires when every condition holds (and, with
/// at_end, on the frame the source's base motion reaches or wraps its end).
struct GraphTransition {
  std::int32_t from = -1;                   ///< source state, -1 = any state but `to`
  std::int32_t to = 0;                      ///< target state
  std::vector<GraphCondition> conditions;   ///< all must hold; none = always
  bool at_end = false;
  float duration = 0.2f;                    ///< crossfade seconds, 0 = cut
  bool sync = false;                        ///< start the target at the source's phase (else at 0)
};

struct AnimGraph {
  std::vector<GraphParameter> parameters;
  std::vector<GraphState> states;             ///< at least one
  std::vector<GraphTransition> transitions;   ///< in priority order: the first that fires wins
  std::int32_t initial = 0;                   ///< state of a new instance
  std::size_t joint_count = 0;                ///< skeleton joints the clips and masks were made for
  std::uint32_t phase_count = 0;              ///< motions over all states and layers (finalize fills)
  std::uint32_t slot_count = 1;               ///< most clips played at once, <= kMaxGraphSlots (finalize fills)
};

/// Checks `graph` and fills its computed fields (triangles, scales, phase
/// offsets, slot count). Errors name the offending field as a JSON pointer in
/// Error::element ("/states/2/blend2d/points"): unknown indices, NaN or
/// out-of-range numbers, unsorted or duplicate points, a degenerate 2-D
/// triangulation, more clips at once than kMaxGraphSlots. On failure `graph` is
/// left partly filled and must not be played.
Status finalizeAnimGraph(AnimGraph& graph);

/// Clips a motion plays at once at most (clip 1, blend1d 2, blend2d 3, fewer points fewer).
std::size_t motionSlots(const GraphMotion& motion);
/// Clips a state plays at once at most: its motion's and its layers'.
std::size_t stateSlots(const GraphState& state);
/// The index of the parameter or state named `name`, -1 when none.
std::int32_t findParameter(const AnimGraph& graph, std::string_view name);
std::int32_t findState(const AnimGraph& graph, std::string_view name);

}  // namespace ossa
