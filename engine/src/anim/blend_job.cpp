#include "ossa/anim/blend_job.hpp"

#include <algorithm>

#include "ossa/anim/interpolate.hpp"
#include "simd4.hpp"

namespace ossa::anim {
namespace {

using simd::F4;
using simd::splat;

// output[0..4) = mix(a, b, t) of four joints; all loads before any store, so
// output may alias a or b.
void blend4(const Trs* a, const Trs* b, const simd::SlerpPoly& poly, Trs* output) {
  F4 ca[10], cb[10], out[10];
  simd::loadTrs4(a, ca);
  simd::loadTrs4(b, cb);
  for (int e : {0, 1, 2, 7, 8, 9}) out[e] = ca[e] + (cb[e] - ca[e]) * poly.t;  // lerp(), lane by lane
  simd::slerp4(ca + 3, cb + 3, poly, out + 3);
  Trs* const dst[4] = {output, output + 1, output + 2, output + 3};
  simd::storeTrs4(out, dst);
}

}  // namespace

bool BlendJob::validate() const {
  return a.size() == b.size() && output.size() == a.size() && weight >= 0.0f && weight <= 1.0f;
}

bool BlendJob::run() const {
  if (!validate()) return false;
  if (weight == 0.0f || weight == 1.0f) {  // exactly one pose
    const std::span<const Trs> src = weight == 0.0f ? a : b;
    if (src.data() != output.data()) std::copy(src.begin(), src.end(), output.begin());
    return true;
  }
  std::size_t i = 0;
  const simd::SlerpPoly poly(weight);  // every joint blends at `weight`
  for (; i + 4 <= output.size(); i += 4) blend4(a.data() + i, b.data() + i, poly, output.data() + i);
  for (; i < output.size(); ++i) {
    Trs r;
    r.translation = lerp(a[i].translation, b[i].translation, weight);
    r.rotation = slerp(a[i].rotation, b[i].rotation, weight);
    r.scale = lerp(a[i].scale, b[i].scale, weight);
    output[i] = r;
  }
  return true;
}

}  // namespace ossa::anim
