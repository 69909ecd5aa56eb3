#version 450
#extension GL_GOOGLE_include_directive : require
// Base colour x texture x vertex colour, lit by one directional light plus ambient:
//   c = albedo * (ambient + (1 - ambient) * max(dot(n, -L), 0))
// Two-sided: back faces (when culling is off) use the flipped normal.
#include "common.glsl"
#include "shadow.glsl"
layout(set = 1, binding = 0) uniform sampler2D albedo_tex;

layout(location = 0) in vec3 in_normal;
layout(location = 1) in vec2 in_uv;
layout(location = 2) in vec4 in_color;
layout(location = 3) in vec3 in_world;
layout(location = 0) out vec4 out_color;
// RECEIVE_SHADOWS: sample the key light's shadow map (the pipelines of shadowed
// frames); off, the shadow code is compiled out and the frame is as before.
layout(constant_id = 2) const bool RECEIVE_SHADOWS = false;

void main() {
  vec3 n = normalize(in_normal);
  if (!gl_FrontFacing) n = -n;
  DrawData d = thisDraw();
  vec4 albedo = d.base_color * in_color;
  if (d.textured != 0u) albedo *= texture(albedo_tex, in_uv);
  float ambient = frame.light_dir_ambient.w;
  float diffuse = max(dot(n, -normalize(frame.light_dir_ambient.xyz)), 0.0) * (RECEIVE_SHADOWS ? shadowFactor(in_world) : 1.0);
  out_color = vec4(albedo.rgb * (ambient + (1.0 - ambient) * diffuse), albedo.a);
}
