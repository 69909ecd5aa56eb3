#version 450
#extension GL_GOOGLE_include_directive : require
// The ground plane, lit like a mesh (normal +Y) and shadowed by the key light.
#include "common.glsl"
#include "shadow.glsl"
layout(location = 0) in vec3 in_world;
layout(location = 0) out vec4 out_color;
void main() {
  float ambient = frame.light_dir_ambient.w;
  float diffuse = max(dot(vec3(0, 1, 0), -normalize(frame.light_dir_ambient.xyz)), 0.0) * shadowFactor(in_world);
  out_color = vec4(frame.ground_color.rgb * (ambient + (1.0 - ambient) * diffuse), 1.0);
}
