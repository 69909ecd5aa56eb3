#version 450
#extension GL_GOOGLE_include_directive : require
// Static mesh vertex shader: one model matrix per instance (palette[offset + instance]),
// no skinning. The baseline the skinned path is measured against.
#include "common.glsl"
layout(std430, set = 0, binding = 0) readonly buffer JointPalette { mat4 joints[]; } palette;

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
layout(location = 3) in vec4 in_color;
layout(location = 6) in vec2 in_uv1;
layout(location = 7) in vec4 in_tangent;  // w: handedness

layout(location = 0) out vec3 out_normal;
layout(location = 1) out vec2 out_uv;
layout(location = 2) out vec4 out_color;
layout(location = 3) out vec3 out_world;
layout(location = 4) out vec2 out_uv1;
layout(location = 5) out vec4 out_tangent;  // world; w: handedness, flipped by a mirroring model matrix
// SHADOW: the depth-only shadow pass, seen from the key light.
layout(constant_id = 1) const bool SHADOW = false;

void main() {
  DrawData d = thisDraw();
  mat4 model = palette.joints[d.palette_offset + uint(gl_InstanceIndex) * d.joint_count];
  vec4 world = model * vec4(in_position, 1.0);
  out_normal = normalize(mat3(model) * in_normal);
  out_uv = in_uv;
  out_uv1 = in_uv1;
  mat3 m3 = mat3(model);
  out_tangent = vec4(m3 * in_tangent.xyz, determinant(m3) < 0.0 ? -in_tangent.w : in_tangent.w);
  out_color = in_color;
  out_world = world.xyz;
  gl_Position = (SHADOW ? frame.shadow_view_proj : frame.view_proj) * world;
}
