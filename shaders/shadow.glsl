// The key light's shadow: PCF over a 3x3-texel footprint of the shadow map (set 0,
// binding 4) with 4 taps of the linear depth-compare sampler, each tap a bilinear
// 2x2 compare, at (+-0.5, +-0.5) texels: tent weights 1-2-1 per axis (the 9-tap
// loop cost 2.25x the samples for the same footprint on lavapipe; performance.md).
// 1 = lit, 0 = in shadow; 1 when shadows are off.
layout(set = 0, binding = 4) uniform sampler2DShadow shadow_map;

float shadowFactor(vec3 world) {
  if (frame.shadow_params.x < 0.5) return 1.0;
  vec4 p = frame.shadow_view_proj * vec4(world, 1.0);
  vec3 c = p.xyz / p.w;
  vec2 uv = c.xy * 0.5 + 0.5;
  if (uv.x < 0.0 || uv.x > 1.0 || uv.y < 0.0 || uv.y > 1.0 || c.z > 1.0) return 1.0;
  float h = 0.5 * frame.shadow_params.z, z = c.z - frame.shadow_params.y;
  float lit = texture(shadow_map, vec3(uv + vec2(-h, -h), z)) + texture(shadow_map, vec3(uv + vec2(h, -h), z)) +
              texture(shadow_map, vec3(uv + vec2(-h, h), z)) + texture(shadow_map, vec3(uv + vec2(h, h), z));
  return lit * 0.25;
}
