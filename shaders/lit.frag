#version 450
#extension GL_GOOGLE_include_directive : require
// The draw's material under the key light and the environment, in linear space (sRGB
// textures are decoded by the sampler; the sRGB target encodes the output):
//   albedo = base_color x texture x vertex colour
//   emission = emission colour x emission texture (when the draw has one)
//   c = emission + directLight(n, v, l) x shadow + environmentLight(n, v)   (pbr.glsl)
// constant (unlit): c = emission + albedo. Then exposure and tone mapping (toDisplay).
// Alpha: mask discards albedo.a < cutoff; blend writes albedo.a (the blend pass blends it);
// opaque writes 1. Two-sided: back faces (when culling is off) use the flipped normal.
#include "common.glsl"
#include "shadow.glsl"
#include "pbr.glsl"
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
  vec3 v = normalize(frame.eye.xyz - in_world);
  Surface s = surfaceOf(albedo, d.f0_roughness.rgb, d.metallic, d.f0_roughness.w, max(dot(n, v), 1e-4));
  float shadow = RECEIVE_SHADOWS ? shadowFactor(in_world) : 1.0;
  vec3 l = -normalize(frame.light_dir_env.xyz);
  return directLight(s, n, v, l, frame.light_color.rgb * shadow) + environmentLight(s, n, v);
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
  out_color = vec4(toDisplay(c + emission), d.alpha_mode == 2u ? albedo.a : 1.0);
}
