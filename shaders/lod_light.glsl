// The shading level of detail's light (Program::lit_lod: LOD_SHADING), computed per vertex by
// skinned.vert and static.vert and interpolated; lit.frag applies it to the fragment's albedo:
//   c = emission + albedo x diffuse + specular (+ (albedo x key diffuse + key specular) x shadow)
// The vertex's surface is the draw's factors and the vertex colour (no texture): the diffuse
// light is the BRDF's diffuse terms for c_diff = 1 - metallic, which the fragment's albedo (with
// its base colour texture) multiplies; F0 takes the untextured base colour. The BRDF is pbr.glsl's
// (directLight's terms, dfgApprox, the environment's specular light from SH9).
// The shadow stays per fragment (RECEIVE_SHADOWS: the key light's terms apart). Two-sided
// back faces get the front face's light. Needs common.glsl and pbr.glsl.
layout(constant_id = 2) const bool RECEIVE_SHADOWS = false;
layout(constant_id = 4) const bool LOD_SHADING = false;  // the ids of lit.frag's constants

layout(location = 6) out vec3 out_lod_diffuse;       // the environment's (and the key light's without shadows): x albedo
layout(location = 7) out vec3 out_lod_specular;      // the environment's (and the key light's without shadows)
layout(location = 8) out vec3 out_lod_key_diffuse;   // RECEIVE_SHADOWS: the key light's, x albedo x shadow; else 0
layout(location = 9) out vec3 out_lod_key_specular;  // RECEIVE_SHADOWS: the key light's, x shadow; else 0

// The light at a vertex of world position `world`, unit world normal n and colour `color`.
void writeLodLight(DrawData d, vec3 world, vec3 n, vec4 color) {
  vec3 key_diffuse = vec3(0.0), key_specular = vec3(0.0), diffuse = vec3(0.0), specular = vec3(0.0);
  if (d.unlit == 0u) {
    vec3 v = normalize(frame.eye.xyz - world);
    Surface s = surfaceOf(d.base_color.rgb * color.rgb, d.f0_roughness.rgb, d.metallic, d.f0_roughness.w,
                          max(dot(n, v), 1e-4), true);
    s.diffuse = vec3(1.0 - d.metallic);
    directLightParts(s, n, v, -normalize(frame.light_dir_env.xyz), frame.light_color.rgb, key_diffuse, key_specular);
    environmentLightParts(s, n, v, diffuse, specular);
  }
  out_lod_diffuse = RECEIVE_SHADOWS ? diffuse : diffuse + key_diffuse;
  out_lod_specular = RECEIVE_SHADOWS ? specular : specular + key_specular;
  out_lod_key_diffuse = RECEIVE_SHADOWS ? key_diffuse : vec3(0.0);
  out_lod_key_specular = RECEIVE_SHADOWS ? key_specular : vec3(0.0);
}
