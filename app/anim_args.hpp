#pragma once
// The Animation option group's values turned into engine components: --ik and --look-at
// (IkGoals), for pose, render and view alike.
#include <string>
#include <vector>

#include "ossa/anim/ik.hpp"
#include "ossa/assets/model_asset.hpp"
#include "ossa/core/result.hpp"
#include "ossa/ecs/world.hpp"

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

/// Adds `goals` to every character root in `roots` (nothing when it holds no goal).
void addIkGoals(World& world, const std::vector<Entity>& roots, const IkGoals& goals);

/// Points every aim goal of every character at `target` (world space): --look-at camera.
void aimAt(World& world, const vec3& target);

}  // namespace ossa::app
