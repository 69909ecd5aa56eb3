#version 450
#extension GL_GOOGLE_include_directive : require
// The background: the environment's radiance (level 0 of the specular map) along the
// pixel's view ray, scaled by the environment intensity, then exposure and tone mapping.
#include "common.glsl"
#include "pbr.glsl"
layout(location = 0) in vec2 in_clip;
layout(location = 0) out vec4 out_color;
void main() {
  vec4 far = frame.inv_view_proj * vec4(in_clip, 1.0, 1.0);
  vec3 d = normalize(far.xyz / far.w - frame.eye.xyz);
  out_color = vec4(toDisplay(frame.light_dir_env.w * prefiltered(d, 0.0)), 1.0);
}
