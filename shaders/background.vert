#version 450
#extension GL_GOOGLE_include_directive : require
// The background: one triangle covering the screen (gl_VertexIndex, no vertex buffer),
// passing its clip-space position on for the view ray.
#include "common.glsl"
layout(location = 0) out vec2 out_clip;
void main() {
  vec2 p = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2)) * 2.0 - 1.0;
  out_clip = p;
  gl_Position = vec4(p, 1.0, 1.0);
}
