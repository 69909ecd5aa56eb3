#version 450
#extension GL_GOOGLE_include_directive : require
// The ground plane: a rough dielectric lit by the key light (shadowed) and the environment's
// diffuse light (pbr.glsl), then exposure and tone mapping. Its colour
// alternates between two tones on 1 m tiles fixed in world space, so a character that root
// motion moves is seen to walk across it (the square itself follows the characters).
#include "common.glsl"
#include "shadow.glsl"
#include "pbr.glsl"
layout(location = 0) in vec3 in_world;
layout(location = 0) out vec4 out_color;

// 1 on one set of tiles, 0 on the other, box-filtered over the pixel's footprint `w`
// (the integral of the square wave across the footprint, per axis), so distant tiles
// fade to the mean instead of aliasing.
float tiles(vec2 p) {
  vec2 w = fwidth(p) + 1e-3;
  vec2 a = abs(fract((p - 0.5 * w) * 0.5) - 0.5);
  vec2 b = abs(fract((p + 0.5 * w) * 0.5) - 0.5);
  vec2 s = 2.0 * (a - b) / w;  // in [-1, 1]: the filtered square wave per axis
  return 0.5 - 0.5 * s.x * s.y;
}

void main() {
  vec3 n = frame.ground_normal.xyz;
  vec3 e = frame.light_color.rgb * (max(dot(n, -normalize(frame.light_dir_env.xyz)), 0.0) * shadowFactor(in_world));
  vec3 v = normalize(cross(vec3(1, 0, 0), n));  // the square's axes (ground.vert)
  vec3 u = cross(n, v);
  vec3 albedo = frame.ground_color.rgb * mix(0.82, 1.0, tiles(vec2(dot(in_world, u), dot(in_world, v))));
  vec3 environment = frame.light_dir_env.w * irradianceSh(n);
  out_color = vec4(toDisplay(albedo * (e / PI + environment)), 1.0);
}
