// The key light's shadow: 3x3 PCF over the shadow map (set 0, binding 4), a
// depth-compare sampler. 1 = lit, 0 = in shadow; 1 when shadows are off.
layout(set = 0, binding = 4) uniform sampler2DShadow shadow_map;

float shadowFactor(vec3 world) {
  if (frame.shadow_params.x < 0.5) return 1.0;
  vec4 p = frame.shadow_view_proj * vec4(world, 1.0);
  vec3 c = p.xyz / p.w;
  vec2 uv = c.xy * 0.5 + 0.5;
  if (uv.x < 0.0 || uv.x > 1.0 || uv.y < 0.0 || uv.y > 1.0 || c.z > 1.0) return 1.0;
  float lit = 0.0;
  float texel = frame.shadow_params.z;
  for (int y = -1; y <= 1; ++y)
    for (int x = -1; x <= 1; ++x) lit += texture(shadow_map, vec3(uv + vec2(x, y) * texel, c.z - frame.shadow_params.y));
  return lit / 9.0;
}
