#version 450
#extension GL_GOOGLE_include_directive : require
// Skeleton overlay: world-space line vertices with a colour, drawn over the mesh.
#include "common.glsl"
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec4 in_color;
layout(location = 0) out vec4 out_color;
void main() {
  out_color = in_color;
  gl_Position = frame.view_proj * vec4(in_position, 1.0);
}
