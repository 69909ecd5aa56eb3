#pragma once
// BlendJob: a crossfade of two local poses.
//
// output[i] = mix(a[i], b[i], weight): translation and scale lerp, rotation
// slerps on the shortest arc. weight 0 gives exactly a, 1 gives exactly b.
// output may alias a or b. Four joints per SSE2 operation, the same
// operations as slerp() and lerp() lane by lane, so the same floats.
#include <span>

#include "ossa/core/math.hpp"

namespace ossa::anim {

struct BlendJob {
  std::span<const Trs> a;   ///< pose at weight 0 (e.g. the clip fading out)
  std::span<const Trs> b;   ///< pose at weight 1 (the clip fading in), same size
  float weight = 0.0f;      ///< in [0, 1]
  std::span<Trs> output;    ///< same size

  bool validate() const;
  /// Writes `output`; returns validate(). Never allocates.
  bool run() const;
};

}  // namespace ossa::anim
