// The metallic-roughness BRDF of glTF 2.0 (Appendix B), image-based lighting and the
// output transform; docs/rendering.md has the formulas. The C++ twins of the environment
// maps are in engine/src/render/environment.cpp (same equirectangular mapping, same SH9
// basis, same DFG table). Needs common.glsl.
layout(set = 0, binding = 6) uniform sampler2D env_specular;  // equirectangular, level i: roughness i / last level
layout(set = 0, binding = 7) uniform sampler2D env_dfg;       // (n.v, roughness) -> (integral Fc G_vis, integral G_vis)

const float PI = 3.14159265358979;
// Perceptual roughness is clamped to this (alpha >= 0.0009): a sharper lobe is below a texel.
const float MIN_ROUGHNESS = 0.03;

// GGX normal distribution, alpha = roughness^2.
float distributionGgx(float ndh, float a) {
  float a2 = a * a;
  float f = ndh * ndh * (a2 - 1.0) + 1.0;
  return a2 / (PI * f * f);
}

// Height-correlated Smith visibility: G / (4 n.l n.v).
float visibilitySmithGgx(float ndl, float ndv, float a) {
  float a2 = a * a;
  float gv = ndl * sqrt(ndv * ndv * (1.0 - a2) + a2);
  float gl = ndv * sqrt(ndl * ndl * (1.0 - a2) + a2);
  float s = gv + gl;
  return s > 0.0 ? 0.5 / s : 0.0;
}

vec3 fresnelSchlick(vec3 f0, float vdh) {
  float m = 1.0 - vdh;
  float m2 = m * m;
  return f0 + (1.0 - f0) * (m2 * m2 * m);
}

// The surface: c_diff = lerp(base, 0, metallic), F0 = lerp(f0, base, metallic).
struct Surface {
  vec3 diffuse;
  vec3 f0;
  float roughness;  // perceptual, clamped
  vec2 dfg;         // env_dfg at (n.v, roughness)
  vec3 energy;      // multiple-scattering compensation 1 + F0 (1 / dfg.y - 1)
};

// env_dfg's two integrals by Karis's analytic fit ("Physically Based Shading on Mobile", 2014:
// F0 scale a and bias b, here (b, a + b)): no texture fetch.
vec2 dfgApprox(float ndv, float roughness) {
  const vec4 c0 = vec4(-1.0, -0.0275, -0.572, 0.022), c1 = vec4(1.0, 0.0425, 1.04, -0.04);
  vec4 r = roughness * c0 + c1;
  float a004 = min(r.x * r.x, exp2(-9.28 * ndv)) * r.x + r.y;
  vec2 ab = vec2(-1.04, 1.04) * a004 + r.zw;
  return vec2(ab.y, ab.x + ab.y);
}

// approx_dfg: dfgApprox instead of the env_dfg table (the shading level of detail, lit.frag).
Surface surfaceOf(vec3 base, vec3 f0, float metallic, float roughness, float ndv, bool approx_dfg) {
  Surface s;
  s.diffuse = base * (1.0 - metallic);
  s.f0 = mix(f0, base, metallic);
  s.roughness = clamp(roughness, MIN_ROUGHNESS, 1.0);
  s.dfg = approx_dfg ? dfgApprox(ndv, s.roughness) : textureLod(env_dfg, vec2(ndv, s.roughness), 0.0).rg;
  s.energy = 1.0 + s.f0 * (1.0 / max(s.dfg.y, 1e-4) - 1.0);
  return s;
}

// One directional light of illuminance `e` from direction l: (f_diffuse + f_specular) e n.l.
vec3 directLight(Surface s, vec3 n, vec3 v, vec3 l, vec3 e) {
  float ndl = dot(n, l);
  if (ndl <= 0.0) return vec3(0.0);
  vec3 h = normalize(l + v);
  float ndv = max(dot(n, v), 1e-4), ndh = max(dot(n, h), 0.0), vdh = max(dot(v, h), 0.0);
  float a = s.roughness * s.roughness;
  vec3 f = fresnelSchlick(s.f0, vdh);
  vec3 diffuse = (1.0 - f) * s.diffuse / PI;
  vec3 specular = f * (distributionGgx(ndh, a) * visibilitySmithGgx(ndl, ndv, a)) * s.energy;
  return (diffuse + specular) * e * ndl;
}

vec2 equirectUv(vec3 d) {
  return vec2(atan(d.z, d.x) / (2.0 * PI) + 0.5, acos(clamp(d.y, -1.0, 1.0)) / PI);
}

// The environment's diffuse radiance for normal n: irradiance / pi from SH9.
vec3 irradianceSh(vec3 n) {
  vec3 c = frame.irradiance_sh[0].rgb * 0.282095;
  c += frame.irradiance_sh[1].rgb * (0.488603 * n.y) + frame.irradiance_sh[2].rgb * (0.488603 * n.z) +
       frame.irradiance_sh[3].rgb * (0.488603 * n.x);
  c += frame.irradiance_sh[4].rgb * (1.092548 * n.x * n.y) + frame.irradiance_sh[5].rgb * (1.092548 * n.y * n.z) +
       frame.irradiance_sh[6].rgb * (0.315392 * (3.0 * n.z * n.z - 1.0)) +
       frame.irradiance_sh[7].rgb * (1.092548 * n.x * n.z) + frame.irradiance_sh[8].rgb * (0.546274 * (n.x * n.x - n.y * n.y));
  return max(c, vec3(0.0));
}

// The environment's radiance around direction d prefiltered for `roughness`.
vec3 prefiltered(vec3 d, float roughness) {
  return textureLod(env_specular, equirectUv(d), roughness * frame.eye.w).rgb;
}

// Image-based light (split sum): diffuse c_diff E(n) (1 - E_spec), specular E_spec L(r) energy.
// sh_specular: L(r) is the SH9 irradiance term along r (the environment as seen by the roughest
// lobe) instead of the prefiltered specular map: no texture fetch, no atan / acos.
vec3 environmentLight(Surface s, vec3 n, vec3 v, bool sh_specular) {
  float k = frame.light_dir_env.w;
  if (k <= 0.0) return vec3(0.0);
  vec3 e = mix(s.dfg.xxx, s.dfg.yyy, s.f0);
  vec3 r = reflect(-v, n);
  vec3 specular = e * (sh_specular ? irradianceSh(r) : prefiltered(r, s.roughness)) * s.energy;
  vec3 diffuse = s.diffuse * irradianceSh(n) * (1.0 - e);
  return k * (diffuse + specular);
}

// Khronos PBR Neutral.
vec3 tonemapNeutral(vec3 c) {
  const float start = 0.8 - 0.04, desaturation = 0.15;
  float x = min(c.r, min(c.g, c.b));
  c -= x < 0.08 ? x - 6.25 * x * x : 0.04;
  float peak = max(c.r, max(c.g, c.b));
  if (peak < start) return c;
  const float d = 1.0 - start;
  float new_peak = 1.0 - d * d / (peak + d - start);
  c *= new_peak / peak;
  float g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0);
  return mix(c, vec3(new_peak), g);
}

// ACES filmic (Narkowicz's fit of the RRT + ODT, input scaled by 0.6).
vec3 tonemapAces(vec3 c) {
  c *= 0.6;
  return clamp((c * (2.51 * c + 0.03)) / (c * (2.43 * c + 0.59) + 0.14), 0.0, 1.0);
}

// Linear scene colour to linear display colour: exposure, then the tone mapper (the sRGB
// target encodes the result).
vec3 toDisplay(vec3 c) {
  c *= frame.output_params.x;
  int mapper = int(frame.output_params.y + 0.5);
  if (mapper == 1) return tonemapNeutral(c);
  if (mapper == 2) return tonemapAces(c);
  return c;
}
