#pragma once
// The Animation option group's values turned into engine components: --ik and --look-at
// (IkGoals), for pose, render and view alike.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ossa/anim/anim_graph_system.hpp"
#include "ossa/anim/ik.hpp"
#include "ossa/assets/model_asset.hpp"
#include "ossa/core/result.hpp"
#include "ossa/ecs/world.hpp"
#include "ossa/render/model_resources.hpp"
#include "ossa/render/scene_renderer.hpp"

namespace ossa::app {

struct AnimArgs;

/// A number list "X,Y,Z" or a name=value spec split at commas, with the text it came from.
struct SpecParts {
  std::string head;                 ///< before the first '=' (a joint name)
  std::vector<std::string> fields;  ///< after it, split at commas
};
/// "NAME=a,b,c" -> {NAME, [a, b, c]}; an error names `flag` and the spec.
Result<SpecParts> splitSpec(const std::string& flag, const std::string& spec);

/// --ik END=X,Y,Z[,pole=X,Y,Z][,weight=W][,soften=S] and --look-at JOINT=X,Y,Z (world space)
/// against `skeleton`. `--look-at JOINT=camera` leaves the target to the caller and sets
/// `*look_at_camera` (view). Errors: an unknown joint, a joint without parent and
/// grandparent (not a chain), a bad number: one line naming the flag and the spec.
Result<IkGoals> parseIkGoals(const SkeletonData& skeleton, const AnimArgs& anim, bool* look_at_camera = nullptr);

/// --foot-ik against `skeleton` (nullopt for off), the plane through the origin tilted by
/// --ground-tilt. Errors: a foot not found or not the end of a chain, one line.
Result<std::optional<FootIk>> parseFootIk(const SkeletonData& skeleton, const AnimArgs& anim);

/// The ground plane --foot-ik and --ground-tilt select, in `settings` (nothing when neither is given).
void applyGroundPlane(const AnimArgs& anim, RenderSettings& settings);

/// Tilts the ground by `degrees` about Z: `settings` and every character's FootIk plane.
void setGroundTilt(World& world, RenderSettings& settings, float degrees);

/// What the Animation option group puts on each character of one model.
struct CharacterSetup {
  IkGoals ik;                   ///< --ik, --look-at
  std::optional<FootIk> feet;   ///< --foot-ik
  bool look_at_camera = false;  ///< --look-at JOINT=camera (view)
  std::string root_motion;      ///< --root-motion: on, off, or empty (on for a clip whose root moves)
  std::vector<AnimationLayer> layers;  ///< pose's --layer, bottom to top
  std::optional<AnimGraphInstance> graph;  ///< --graph, with the --param values set
};
/// The Animation option group against one model; `camera_allowed`: the command has a camera
/// to look at (view). The error is one line without the file name.
Result<CharacterSetup> parseCharacterSetup(const ModelResources& model, const AnimArgs& anim, bool camera_allowed);
/// The line for an error of parseCharacterSetup on `model`: the graph's own file, line and JSON
/// pointer when it names them, else the model's file and the message.
std::string setupError(const std::string& model, const Error& e);

/// Puts `setup` on every character root in `roots`: IK goals, foot IK, the layers, and
/// (unless --root-motion off) RootMotion, enabled as rootMotionOn() says for the clip each plays.
void addCharacterSetup(World& world, const std::vector<Entity>& roots, const CharacterSetup& setup);
/// --root-motion for `clip` on `skeleton`: on, off, or (empty) whether the clip's root moves.
bool rootMotionOn(const std::string& root_motion, const AnimationClip* clip, const SkeletonData& skeleton);

/// rootMotionOn() remembered per clip: anim::clipMoves samples the clip (and allocates), so
/// a grid of characters playing one clip, or a viewer switching between clips, asks it once
/// per clip. An entry whose clip was freed never matches (it is held weakly).
class RootMotionCache {
 public:
  bool on(const std::string& root_motion, const std::shared_ptr<const AnimationClip>& clip, const SkeletonData& skeleton);

 private:
  std::vector<std::pair<std::weak_ptr<const AnimationClip>, bool>> seen_;
};

/// --graph FILE against `model` with --param NAME=VALUE applied (nullopt without --graph).
/// Errors: the graph's own (FILE: /json/pointer: what), or a --param naming no parameter.
Result<std::optional<AnimGraphInstance>> parseGraph(const ModelResources& model, const AnimArgs& anim);

/// pose's --layer CLIP[,weight=W][,mask=JOINT][,mode=override|additive] against `model`.
Result<AnimationLayer> parseLayer(const ModelResources& model, const std::string& spec);

/// Points every aim goal of every character at `target` (world space): --look-at camera.
void aimAt(World& world, const vec3& target);

}  // namespace ossa::app
