// The skinning function. The CPU reference (anim SkinningJob) does the same math:
//   p' = sum_k w_k * (P[j_k] * vec4(p, 1))
//   n' = normalize(sum_k w_k * (P[j_k] * vec4(n, 0)))
// Joint palette: std430 array of column-major mat4 (gpu_types.hpp).
layout(std430, set = 0, binding = 0) readonly buffer JointPalette { mat4 joints[]; } palette;

mat4 skinMatrix(uint base, uvec4 j, vec4 w) {
  float total = w.x + w.y + w.z + w.w;
  w = total > 0.0 ? w / total : vec4(1.0, 0.0, 0.0, 0.0);
  return w.x * palette.joints[base + j.x] + w.y * palette.joints[base + j.y] +
         w.z * palette.joints[base + j.z] + w.w * palette.joints[base + j.w];
}
