#version 450
#extension GL_GOOGLE_include_directive : require
// The ground plane: a square of side 2 * ground.w centred at ground.xyz in the plane of
// normal ground_normal (+Y unless tilted), made from gl_VertexIndex (6 vertices, no vertex
// buffer). Its sides run along v = normalize(X x n) and u = n x v (for a plane tilted about
// Z, u is X tilted and v is Z).
#include "common.glsl"
layout(location = 0) out vec3 out_world;
void main() {
  const vec2 corners[6] = vec2[](vec2(-1, -1), vec2(-1, 1), vec2(1, 1), vec2(-1, -1), vec2(1, 1), vec2(1, -1));
  vec2 c = corners[gl_VertexIndex] * frame.ground.w;
  vec3 n = frame.ground_normal.xyz;
  vec3 v = normalize(cross(vec3(1, 0, 0), n));
  vec3 u = cross(n, v);
  vec3 world = frame.ground.xyz + c.x * u + c.y * v;
  out_world = world;
  gl_Position = frame.view_proj * vec4(world, 1.0);
}
