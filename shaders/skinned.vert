#version 450
#extension GL_GOOGLE_include_directive : require
// Skinned mesh vertex shader: blends up to 4 joint matrices for the position
// (w = 1) and the normal (w = 0, renormalized), or with SKINNING 1 and 2 up to
// 4 dual quaternions (skinning.glsl). With the WRITE_BACK
// specialization constant it also stores the skinned position into the output
// buffer (used by `ossa pose --gpu`, drawn as points with rasterization off).
#include "common.glsl"
#include "skinning.glsl"
#include "morph.glsl"

layout(constant_id = 0) const bool WRITE_BACK = false;
layout(std430, set = 0, binding = 1) writeonly buffer SkinnedOut { vec4 positions[]; } skinned_out;

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
layout(location = 3) in vec4 in_color;
layout(location = 4) in uvec4 in_joints;
layout(location = 5) in vec4 in_weights;
layout(location = 6) in vec2 in_uv1;
layout(location = 7) in vec4 in_tangent;  // w: handedness

layout(location = 0) out vec3 out_normal;
layout(location = 1) out vec2 out_uv;
layout(location = 2) out vec4 out_color;
layout(location = 3) out vec3 out_world;
layout(location = 4) out vec2 out_uv1;
layout(location = 5) out vec4 out_tangent;  // world; w: handedness, flipped by a mirroring skin
// SHADOW: the depth-only shadow pass, seen from the key light.
layout(constant_id = 1) const bool SHADOW = false;

void main() {
  DrawData d = thisDraw();
  uint base = d.palette_offset + uint(gl_InstanceIndex) * d.joint_count;
  vec3 position = in_position, n = in_normal, t = in_tangent.xyz;
  float handedness = in_tangent.w;
  applyMorphs(pc.draw_index, uint(gl_InstanceIndex), uint(gl_VertexIndex), position, n);  // before skinning
  vec4 world;
  if (SKINNING == 0) {
    mat4 skin = skinMatrix(base, in_joints, in_weights);
    world = skin * vec4(position, 1.0);
    n = (skin * vec4(n, 0.0)).xyz;
    t = (skin * vec4(t, 0.0)).xyz;
    if (determinant(mat3(skin)) < 0.0) handedness = -handedness;
  } else {  // dual quaternions
    skinDualQuat(base, in_joints, in_weights, position, n, t);
    world = vec4(position, 1.0);
  }
  float len = length(n);
  out_normal = len > 0.0 ? n / len : vec3(0.0, 1.0, 0.0);
  out_uv = in_uv;
  out_uv1 = in_uv1;
  out_tangent = vec4(t, handedness);
  out_color = in_color;
  if (WRITE_BACK) {
    skinned_out.positions[d.output_offset + uint(gl_VertexIndex)] = vec4(world.xyz, 1.0);
    gl_PointSize = 1.0;
  }
  out_world = world.xyz;
  gl_Position = (SHADOW ? frame.shadow_view_proj : frame.view_proj) * world;
}
