#version 450
#extension GL_GOOGLE_include_directive : require
// The draw's material, lit by one directional light plus ambient, in linear space
// (sRGB textures are decoded by the sampler; the sRGB target encodes the output):
//   albedo = base_color x texture x vertex colour
//   emission = emission colour x emission texture (when the draw has one)
//   c = emission + albedo x (ambient + (1 - ambient) x max(n.l, 0) x shadow)
//              + specular x max(n.h, 0)^shininess x shadow      (Blinn-Phong, h = normalize(l + v))
// constant (unlit): c = emission + albedo. Alpha: mask discards albedo.a < cutoff;
// blend writes albedo.a (the blend pass blends it); opaque writes 1.
// Two-sided: back faces (when culling is off) use the flipped normal.
#include "common.glsl"
#include "shadow.glsl"
layout(set = 1, binding = 0) uniform sampler2D albedo_tex;
layout(set = 3, binding = 0) uniform sampler2D emission_tex;

layout(location = 0) in vec3 in_normal;
layout(location = 1) in vec2 in_uv;
layout(location = 2) in vec4 in_color;
layout(location = 3) in vec3 in_world;
layout(location = 0) out vec4 out_color;
// RECEIVE_SHADOWS: sample the key light's shadow map (the pipelines of shadowed
// frames); off, the shadow code is compiled out.
layout(constant_id = 2) const bool RECEIVE_SHADOWS = false;

vec3 lit(DrawData d, vec3 albedo, vec3 n) {
  vec3 l = -normalize(frame.light_dir_ambient.xyz);
  float ambient = frame.light_dir_ambient.w;
  float shadow = RECEIVE_SHADOWS ? shadowFactor(in_world) : 1.0;
  float ndl = max(dot(n, l), 0.0);
  vec3 v = normalize(frame.eye.xyz - in_world);
  vec3 h = normalize(l + v);
  float ndh = max(dot(n, h), 0.0);
  float spec = ndl > 0.0 && ndh > 0.0 ? pow(ndh, max(d.specular_shininess.w, 1.0)) : 0.0;
  return albedo * (ambient + (1.0 - ambient) * ndl * shadow) + d.specular_shininess.rgb * (spec * shadow);
}

void main() {
  vec3 n = normalize(in_normal);
  if (!gl_FrontFacing) n = -n;
  DrawData d = thisDraw();
  vec4 albedo = d.base_color * in_color;
  if (d.textured != 0u) albedo *= texture(albedo_tex, in_uv);
  if (d.alpha_mode == 1u && albedo.a < d.emission_cutoff.w) discard;
  vec3 c = d.unlit != 0u ? albedo.rgb : lit(d, albedo.rgb, n);
  vec3 emission = d.emission_cutoff.rgb;
  if (d.emission_textured != 0u) emission *= texture(emission_tex, in_uv).rgb;
  out_color = vec4(c + emission, d.alpha_mode == 2u ? albedo.a : 1.0);
}
