#version 450
#extension GL_GOOGLE_include_directive : require
// The draw's material under the key light and the environment, in linear space (sRGB
// textures are decoded by the sampler; the sRGB target encodes the output). Every texture
// reads its own UV set through its transform (material.glsl):
//   albedo = base_color x base colour texture x vertex colour
//   metallic = metallic x MR.b, roughness = roughness x MR.g   (metallic-roughness texture)
//   n = normalize(TBN (2 N.xyz - 1) x (scale, scale, 1))     (normal texture; T = tangent.xyz,
//       B = tangent.w x cross(n, T), the glTF sample viewer's frame)
//   ao = 1 + strength x (occlusion.r - 1)                     (occlusion texture)
//   emission = emission colour x emission texture (when the draw has one)
//   c = emission + directLight(n, v, l) x shadow + environmentLight(n, v) x ao   (pbr.glsl)
// constant (unlit): c = emission + albedo. Then exposure and tone mapping (toDisplay).
// LOD_SHADING (Program::lit_lod, the scene pass's draws at FrameDesc::lod_shading_level or coarser):
// the same BRDF without the metallic-roughness, normal and occlusion textures (their factors only),
// the DFG integrals by dfgApprox and the environment's specular light from SH9 (pbr.glsl).
// Alpha: mask discards albedo.a < cutoff; blend writes albedo.a (the blend pass blends it);
// opaque writes 1. Two-sided: back faces (when culling is off) use the flipped normal.
#include "common.glsl"
#include "shadow.glsl"
#include "pbr.glsl"
#include "material.glsl"
layout(set = 1, binding = 1) uniform sampler2D metallic_roughness_tex;
layout(set = 1, binding = 2) uniform sampler2D normal_tex;
layout(set = 1, binding = 3) uniform sampler2D occlusion_tex;
layout(set = 1, binding = 4) uniform sampler2D emission_tex;

layout(location = 0) in vec3 in_normal;
layout(location = 1) in vec2 in_uv;
layout(location = 2) in vec4 in_color;
layout(location = 3) in vec3 in_world;
layout(location = 4) in vec2 in_uv1;
layout(location = 5) in vec4 in_tangent;
layout(location = 0) out vec4 out_color;
// RECEIVE_SHADOWS: sample the key light's shadow map (the pipelines of shadowed
// frames); off, the shadow code is compiled out.
layout(constant_id = 2) const bool RECEIVE_SHADOWS = false;
layout(constant_id = 4) const bool LOD_SHADING = false;

vec4 sampleSlot(sampler2D tex, DrawData d, uint slot) { return sampleSlot(tex, d, slot, in_uv, in_uv1); }

// The shading normal of the front face: the normal map's, or the interpolated normal.
vec3 shadingNormal(DrawData d, vec3 n) {
  if (LOD_SHADING || (d.maps & MAP_NORMAL) == 0u) return n;
  vec3 m = sampleSlot(normal_tex, d, SLOT_NORMAL).xyz * 2.0 - 1.0;
  m.xy *= d.normal_scale;
  vec3 t = in_tangent.xyz - n * dot(n, in_tangent.xyz);
  float len2 = dot(t, t);
  t = len2 > 1e-12 ? t * inversesqrt(len2) : vec3(0.0);
  vec3 b = cross(n, t) * (in_tangent.w < 0.0 ? -1.0 : 1.0);
  vec3 mapped = len2 > 1e-12 ? m.x * t + m.y * b + m.z * n : n;
  return dot(mapped, mapped) > 0.0 ? normalize(mapped) : n;
}

vec3 lit(DrawData d, vec3 albedo, vec3 n) {
  vec3 v = normalize(frame.eye.xyz - in_world);
  float metallic = d.metallic, roughness = d.f0_roughness.w, ao = 1.0;
  if (!LOD_SHADING && (d.maps & MAP_METALLIC_ROUGHNESS) != 0u) {
    vec4 mr = sampleSlot(metallic_roughness_tex, d, SLOT_METALLIC_ROUGHNESS);
    metallic *= mr.b;
    roughness *= mr.g;
  }
  if (!LOD_SHADING && (d.maps & MAP_OCCLUSION) != 0u)
    ao = 1.0 + d.occlusion_strength * (sampleSlot(occlusion_tex, d, SLOT_OCCLUSION).r - 1.0);
  Surface s = surfaceOf(albedo, d.f0_roughness.rgb, metallic, roughness, max(dot(n, v), 1e-4), LOD_SHADING);
  float shadow = RECEIVE_SHADOWS ? shadowFactor(in_world) : 1.0;
  vec3 l = -normalize(frame.light_dir_env.xyz);
  return directLight(s, n, v, l, frame.light_color.rgb * shadow) + environmentLight(s, n, v, LOD_SHADING) * ao;
}

void main() {
  DrawData d = thisDraw();
  vec3 n = shadingNormal(d, normalize(in_normal));
  if (!gl_FrontFacing) n = -n;
  vec4 albedo = d.base_color * in_color;
  if (d.textured != 0u) albedo *= sampleSlot(albedo_tex, d, SLOT_BASE_COLOR);
  if (d.alpha_mode == 1u && albedo.a < d.emission_cutoff.w) discard;
  vec3 c = d.unlit != 0u ? albedo.rgb : lit(d, albedo.rgb, n);
  vec3 emission = d.emission_cutoff.rgb;
  if (d.emission_textured != 0u) emission *= sampleSlot(emission_tex, d, SLOT_EMISSION).rgb;
  out_color = vec4(toDisplay(c + emission), d.alpha_mode == 2u ? albedo.a : 1.0);
}
