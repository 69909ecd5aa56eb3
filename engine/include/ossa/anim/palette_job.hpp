#pragma once
// PaletteJob: the joint palette a skinned mesh is drawn with.
//   palette[i] = model[skin.joints[i]] * skin.inverse_bind[i] * skin.bind_shape
// A palette matrix maps a bind-pose mesh-space position to model space.
#include <span>

#include "ossa/assets/model_asset.hpp"
#include "ossa/core/math.hpp"

namespace ossa::anim {

struct PaletteJob {
  std::span<const mat4> model;     ///< model-space matrices of the skeleton (LocalToModelJob)
  const SkinData* skin = nullptr;  ///< joints index `model`; required
  std::span<mat4> output;          ///< size skin->joints.size()

  bool validate() const;
  /// Writes `output`; returns validate(). Never allocates.
  bool run() const;
};

}  // namespace ossa::anim
