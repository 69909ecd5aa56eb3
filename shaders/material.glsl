// The material's textures (set 1, TextureTable's material sets; binding = MaterialSlot) and
// the coordinates each reads: its UV set (DrawData::uv_sets) through its KHR_texture_transform,
// uv' = T(offset) R(rotation) S(scale) uv (DrawData::uv_transform rows). Needs common.glsl.
layout(set = 1, binding = 0) uniform sampler2D albedo_tex;

const uint SLOT_BASE_COLOR = 0u, SLOT_METALLIC_ROUGHNESS = 1u, SLOT_NORMAL = 2u, SLOT_OCCLUSION = 3u, SLOT_EMISSION = 4u;
const uint MAP_METALLIC_ROUGHNESS = 1u, MAP_NORMAL = 2u, MAP_OCCLUSION = 4u;

// Texture `slot` of draw d at the fragment with UV sets uv0 and uv1. The gradients are the
// transform's linear part times the UV set's own screen derivatives, rather than the
// derivatives of the transformed uv: those would difference the DrawData of the quad's helper
// fragments, which a rasterizer need not load (lavapipe reads zeros there, and picked a
// coarse mip level along triangle edges).
vec4 sampleSlot(sampler2D tex, DrawData d, uint slot, vec2 uv0, vec2 uv1) {
  bool second = ((d.uv_sets >> slot) & 1u) != 0u;
  vec4 r0 = d.uv_transform[2u * slot], r1 = d.uv_transform[2u * slot + 1u];
  mat2 linear = mat2(r0.x, r1.x, r0.y, r1.y);  // columns
  vec2 uv = second ? uv1 : uv0;
  vec2 dx = second ? dFdx(uv1) : dFdx(uv0), dy = second ? dFdy(uv1) : dFdy(uv0);
  return textureGrad(tex, linear * uv + vec2(r0.z, r1.z), linear * dx, linear * dy);
}
