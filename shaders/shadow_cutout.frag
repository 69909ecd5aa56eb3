#version 450
#extension GL_GOOGLE_include_directive : require
// The shadow pass's fragment stage for cutout (mask) and blended materials: the
// draw's alpha as lit.frag computes it (base colour x vertex colour x texture);
// a texel below the cutoff writes no depth, so it casts no shadow. Mask uses the
// material's cutoff; blended surfaces cast where alpha >= 0.5 (docs/rendering.md).
// Opaque draws keep the depth-only pipelines (no fragment stage).
#include "common.glsl"
#include "material.glsl"

layout(location = 0) in vec3 in_normal;  // declared so the vertex outputs match (lit.frag's inputs); unused
layout(location = 1) in vec2 in_uv;
layout(location = 2) in vec4 in_color;
layout(location = 3) in vec3 in_world;   // unused, as in_normal
layout(location = 4) in vec2 in_uv1;
layout(location = 5) in vec4 in_tangent;  // unused, as in_normal

void main() {
  DrawData d = thisDraw();
  float alpha = d.base_color.a * in_color.a;
  if (d.textured != 0u) alpha *= sampleSlot(albedo_tex, d, SLOT_BASE_COLOR, in_uv, in_uv1).a;
  float cutoff = d.alpha_mode == 1u ? d.emission_cutoff.w : 0.5;
  if (alpha < cutoff) discard;
}
