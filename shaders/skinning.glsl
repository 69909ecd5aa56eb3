// The skinning functions. The CPU references do the same math:
//   linear (anim SkinningJob):
//     p' = sum_k w_k * (P[j_k] * vec4(p, 1))
//     n' = normalize(sum_k w_k * (P[j_k] * vec4(n, 0)))
//   dual quaternions (anim DualQuatSkinningJob, SKINNING 1 and 2): see skinDualQuat().
// Joint palette: std430 array of column-major mat4 (gpu_types.hpp), laid out
// as PaletteLayout says (gpu.hpp): SKINNING 0 one mat4 per joint; 1 two joints
// per mat4 (real, dual, real, dual); 2 two mat4 per joint (scale, then real, dual).
layout(std430, set = 0, binding = 0) readonly buffer JointPalette { mat4 joints[]; } palette;
// The same buffer as vec4s, for the dual quaternions (2 x vec4 per joint).
layout(std430, set = 0, binding = 0) readonly buffer JointPaletteVec4 { vec4 v[]; } palette_vec4;

// SKINNING: 0 linear blend, 1 dual quaternions, 2 dual quaternions with Blender's scale part.
layout(constant_id = 3) const int SKINNING = 0;

vec4 skinWeights(vec4 w) {
  float total = w.x + w.y + w.z + w.w;
  return total > 0.0 ? w / total : vec4(1.0, 0.0, 0.0, 0.0);
}

mat4 skinMatrix(uint base, uvec4 j, vec4 w) {
  w = skinWeights(w);
  return w.x * palette.joints[base + j.x] + w.y * palette.joints[base + j.y] +
         w.z * palette.joints[base + j.z] + w.w * palette.joints[base + j.w];
}

// The first vec4 (real part) of joint j's dual quaternion; the dual part follows it.
uint dqIndex(uint base, uint j) { return SKINNING == 2 ? (base + 2u * j + 1u) * 4u : base * 4u + 2u * j; }

vec3 dqRotate(vec4 r, vec3 v) { return v + 2.0 * cross(r.xyz, cross(r.xyz, v) + r.w * v); }

// Dual-quaternion skinning of position p and normal n (in place):
//   s_k = sign(dot(real_k, real_0)), b = sum_k s_k w_k q_k, b /= |b.real| (identity when 0)
//   S = sum_k w_k scale_k (SKINNING 2 only), p' = b (S p), n' = normalize(rot(b) (S n)), the tangent t as n
void skinDualQuat(uint base, uvec4 j, vec4 w, inout vec3 p, inout vec3 n, inout vec3 t) {
  w = skinWeights(w);
  uint i0 = dqIndex(base, j.x);
  vec4 r0 = palette_vec4.v[i0];
  vec4 real = w.x * r0, dual = w.x * palette_vec4.v[i0 + 1u];
  for (int k = 1; k < 4; ++k) {
    uint i = dqIndex(base, j[k]);
    vec4 r = palette_vec4.v[i];
    float s = dot(r, r0) < 0.0 ? -w[k] : w[k];
    real += s * r;
    dual += s * palette_vec4.v[i + 1u];
  }
  float len = length(real);
  if (len > 1e-20) {
    real /= len;
    dual /= len;
  } else {
    real = vec4(0.0, 0.0, 0.0, 1.0);
    dual = vec4(0.0);
  }
  if (SKINNING == 2) {
    mat4 s = w.x * palette.joints[base + 2u * j.x] + w.y * palette.joints[base + 2u * j.y] +
             w.z * palette.joints[base + 2u * j.z] + w.w * palette.joints[base + 2u * j.w];
    p = (s * vec4(p, 1.0)).xyz;
    n = (s * vec4(n, 0.0)).xyz;
    t = (s * vec4(t, 0.0)).xyz;
  }
  vec3 translation = 2.0 * (real.w * dual.xyz - dual.w * real.xyz + cross(real.xyz, dual.xyz));
  p = dqRotate(real, p) + translation;
  n = dqRotate(real, n);
  t = dqRotate(real, t);
}
