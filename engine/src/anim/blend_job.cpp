#include "ossa/anim/blend_job.hpp"

#include "ossa/anim/interpolate.hpp"

namespace ossa::anim {

bool BlendJob::validate() const {
  return a.size() == b.size() && output.size() == a.size() && weight >= 0.0f && weight <= 1.0f;
}

bool BlendJob::run() const {
  if (!validate()) return false;
  for (std::size_t i = 0; i < output.size(); ++i) {
    if (weight == 0.0f) { output[i] = a[i]; continue; }
    if (weight == 1.0f) { output[i] = b[i]; continue; }
    Trs r;
    r.translation = lerp(a[i].translation, b[i].translation, weight);
    r.rotation = slerp(a[i].rotation, b[i].rotation, weight);
    r.scale = lerp(a[i].scale, b[i].scale, weight);
    output[i] = r;
  }
  return true;
}

}  // namespace ossa::anim
