#version 450
#extension GL_GOOGLE_include_directive : require
// The ground plane: a square of side 2 * ground.w centred at ground.xyz, facing +Y,
// made from gl_VertexIndex (6 vertices, no vertex buffer).
#include "common.glsl"
layout(location = 0) out vec3 out_world;
void main() {
  const vec2 corners[6] = vec2[](vec2(-1, -1), vec2(-1, 1), vec2(1, 1), vec2(-1, -1), vec2(1, 1), vec2(1, -1));
  vec2 c = corners[gl_VertexIndex] * frame.ground.w;
  vec3 world = frame.ground.xyz + vec3(c.x, 0.0, c.y);
  out_world = world;
  gl_Position = frame.view_proj * vec4(world, 1.0);
}
