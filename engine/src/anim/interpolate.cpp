#include "ossa/anim/interpolate.hpp"

#include <cmath>

namespace ossa::anim {

// Eberly, "A Fast and Accurate Algorithm for Computing SLERP" (2011): the slerp
// coefficients sin(t*theta)/sin(theta) written as a polynomial in (cos(theta) - 1)
// and evaluated in Horner form; the last term carries his mu correction.
quat slerp(quat a, quat b, float t) {
  float x = glm::dot(a, b);
  if (x < 0.0f) {  // shortest arc
    b = -b;
    x = -x;
  }
  if (x > 1.0f) x = 1.0f;
  if (x < 0.5f) {
    // Beyond 120 degrees apart the polynomial loses digits (1e-5 near 170
    // degrees); such far-apart keys are rare, so use the trigonometric form.
    const float theta = std::acos(x);
    const float inv = 1.0f / std::sin(theta);
    const float ca = std::sin((1.0f - t) * theta) * inv, cb = std::sin(t * theta) * inv;
    const quat r(a.w * ca + b.w * cb, a.x * ca + b.x * cb, a.y * ca + b.y * cb, a.z * ca + b.z * cb);
    return r * (1.0f / std::sqrt(glm::dot(r, r)));
  }
  constexpr float kOnePlusMu = 1.90110745351730037f;
  constexpr float u[8] = {1.0f / (1 * 3), 1.0f / (2 * 5), 1.0f / (3 * 7), 1.0f / (4 * 9),
                          1.0f / (5 * 11), 1.0f / (6 * 13), 1.0f / (7 * 15), kOnePlusMu / (8 * 17)};
  constexpr float v[8] = {1.0f / 3, 2.0f / 5, 3.0f / 7, 4.0f / 9,
                          5.0f / 11, 6.0f / 13, 7.0f / 15, kOnePlusMu * 8 / 17};
  const float xm1 = x - 1.0f;
  const float d = 1.0f - t;
  const float t2 = t * t, d2 = d * d;
  // Always the full 8-term form: a data-dependent number of terms costs more
  // in mispredicted branches (random key pairs) than the terms it saves.
  float ct = 1.0f, cd = 1.0f;
  for (int i = 7; i >= 0; --i) {  // Horner: one multiply-add per step, unrolled
    ct = 1.0f + (u[i] * t2 - v[i]) * xm1 * ct;
    cd = 1.0f + (u[i] * d2 - v[i]) * xm1 * cd;
  }
  ct *= t;
  cd *= d;
  const quat r(a.w * cd + b.w * ct, a.x * cd + b.x * ct, a.y * cd + b.y * ct, a.z * cd + b.z * ct);
  return r * (1.0f / std::sqrt(glm::dot(r, r)));
}

}  // namespace ossa::anim
