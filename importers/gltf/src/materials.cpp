// materials[] onto MaterialData, the glTF metallic-roughness model as it is:
// base colour, metallic and roughness factors and textures, normal, occlusion and
// emissive textures, texCoord 0/1, alpha modes, and the extensions
// KHR_texture_transform, KHR_materials_emissive_strength, KHR_materials_unlit and
// KHR_materials_pbrSpecularGlossiness (converted). docs/gltf.md "Materials".
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gltf_internal.hpp"

namespace ossa::gltf {
namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

/// A number member: absent -> `def`; not finite -> `def` with a warning; outside
/// [lo, hi] -> clamped with a warning. (Not a number at all is an error, as everywhere.)
float factorOf(Doc& doc, const json& obj, const Ptr& at, const char* key, double def, double lo, double hi) {
  const json* v = member(doc, obj, at, key);
  if (!v) return static_cast<float>(def);
  if (!v->is_number()) fail(doc, at / key, "is not a number");
  const double x = v->get<double>();
  if (!std::isfinite(x)) {
    doc.warn((at / key).str() + ": is not a finite number; " + num(def) + " is used");
    return static_cast<float>(def);
  }
  if (x >= lo && x <= hi) return static_cast<float>(x);
  const double c = std::clamp(x, lo, hi);
  doc.warn((at / key).str() + ": " + num(x) + " is outside " + num(lo) + ".." + num(hi) + "; " + num(c) + " is used");
  return static_cast<float>(c);
}

/// An array member of `n` numbers, each read as factorOf reads one (n <= 4).
vec4 factorsOf(Doc& doc, const json& obj, const Ptr& at, const char* key, vec4 def, std::size_t n, double lo, double hi) {
  const json* v = member(doc, obj, at, key);
  if (!v) return def;
  if (!v->is_array() || v->size() != n) fail(doc, at / key, "is not an array of " + std::to_string(n) + " numbers");
  vec4 out = def;
  for (std::size_t i = 0; i < n; ++i) {
    const json& x = (*v)[i];
    if (!x.is_number()) fail(doc, at / key / i, "is not a number");
    const double d = x.get<double>();
    const double c = std::isfinite(d) ? std::clamp(d, lo, hi) : double(def[int(i)]);
    if (c != d) doc.warn((at / key / i).str() + ": " + num(d) + " is not in " + num(lo) + ".." + num(hi) + "; " + num(c) + " is used");
    out[int(i)] = static_cast<float>(c);
  }
  return out;
}

/// texCoord: 0 or 1 (the sets MeshData holds); another set is warned and 0 is used.
int texCoordOf(Doc& doc, const json& obj, const Ptr& at) {
  const std::uint64_t tc = uintOf(doc, obj, at, "texCoord", 0);
  if (tc <= 1) return static_cast<int>(tc);
  doc.warn((at / "texCoord").str() + ": TEXCOORD_" + std::to_string(tc) + " is not read (TEXCOORD_0 and TEXCOORD_1 are); TEXCOORD_0 is used");
  return 0;
}

/// A textureInfo's coordinates: its texCoord, then KHR_texture_transform (whose own texCoord wins).
TextureMapping readMapping(Doc& doc, const json& info, const Ptr& ip) {
  TextureMapping m;
  m.tex_coord = texCoordOf(doc, info, ip);
  const json* ext = member(doc, info, ip, "extensions");
  const json* tt = ext ? member(doc, *ext, ip / "extensions", "KHR_texture_transform") : nullptr;
  if (!tt) return m;
  const Ptr tp = ip / "extensions" / "KHR_texture_transform";
  if (!tt->is_object()) fail(doc, tp, "is not an object");
  constexpr double kBig = 1e6;  // a transform beyond this is not a texture placement
  const vec4 offset = factorsOf(doc, *tt, tp, "offset", vec4(0.0f), 2, -kBig, kBig);
  const vec4 scale = factorsOf(doc, *tt, tp, "scale", vec4(1.0f), 2, -kBig, kBig);
  m.transform.offset = vec2(offset);
  m.transform.rotation = factorOf(doc, *tt, tp, "rotation", 0.0, -kBig, kBig);
  m.transform.scale = vec2(scale);
  if (tt->contains("texCoord")) m.tex_coord = texCoordOf(doc, *tt, tp);
  return m;
}

/// The textureInfo `key` of `obj`: its image and coordinates. Absent: no image. A texture
/// index that does not exist, or a texture without a source, is warned: no image.
TextureSlot readTexture(Doc& doc, const json& obj, const Ptr& at, const char* key) {
  TextureSlot slot;
  const json* info = member(doc, obj, at, key);
  if (!info) return slot;
  const Ptr ip = at / key;
  if (!info->is_object()) fail(doc, ip, "is not an object");
  slot.uv = readMapping(doc, *info, ip);
  const json& textures = topArray(doc, "textures");
  const std::uint64_t t = uintOf(doc, *info, ip, "index", UINT64_MAX);
  if (t == UINT64_MAX) fail(doc, ip / "index", "is missing");
  if (t >= textures.size()) {
    doc.warn((ip / "index").str() + ": texture " + std::to_string(t) + " does not exist (" + std::to_string(textures.size()) +
             " textures); the material has no " + key);
    return slot;
  }
  const Ptr tp = Ptr{} / "textures" / static_cast<std::size_t>(t);
  const std::size_t images = topArray(doc, "images").size();
  const std::uint64_t src = uintOf(doc, textures[t], tp, "source", UINT64_MAX);
  if (src == UINT64_MAX) {
    doc.warn(tp.str() + ": a texture without a source (or only an extension's) is not drawn");
  } else if (src >= images) {
    doc.warn((tp / "source").str() + ": image " + std::to_string(src) + " does not exist (" + std::to_string(images) +
             " images); the material has no " + key);
  } else {
    slot.image = static_cast<std::int32_t>(src);
  }
  return slot;
}

/// The Blinn-Phong equivalent of the PBR parameters, kept in `specular` and `shininess`
/// (for plugins and inspect): F0 = mix(f0, base, metallic) x (1 - roughness), and the
/// exponent of a Beckmann lobe as wide, 2 / alpha^2 - 2 with alpha = roughness^2.
void blinnPhongEquivalent(MaterialData& m) {
  const vec3 f0 = glm::mix(m.f0, vec3(m.base_color), m.metallic);
  m.specular = glm::clamp(f0 * (1.0f - m.roughness), vec3(0.0f), vec3(1.0f));
  const float alpha = std::max(m.roughness * m.roughness, 1e-3f);
  m.shininess = std::clamp(2.0f / (alpha * alpha) - 2.0f, 1.0f, kMaxShininess);
}

/// KHR_materials_pbrSpecularGlossiness, converted (spec_gloss.cpp); it replaces the
/// metallic-roughness reading, as the extension says a reader that knows it should.
void readSpecularGlossiness(Doc& doc, const json& mat, const Ptr& at, MaterialData& m) {
  const json* ext = member(doc, mat, at, "extensions");
  const json* sg = ext && ext->is_object() ? member(doc, *ext, at / "extensions", "KHR_materials_pbrSpecularGlossiness") : nullptr;
  if (!sg) return;
  const Ptr sp = at / "extensions" / "KHR_materials_pbrSpecularGlossiness";
  if (!sg->is_object()) fail(doc, sp, "is not an object");
  SpecGlossFactors f;
  f.diffuse = factorsOf(doc, *sg, sp, "diffuseFactor", vec4(1.0f), 4, 0.0, 1.0);
  f.specular = vec3(factorsOf(doc, *sg, sp, "specularFactor", vec4(1.0f), 3, 0.0, 1.0));
  f.glossiness = factorOf(doc, *sg, sp, "glossinessFactor", 1.0, 0.0, 1.0);
  const MetalRough c = specularGlossinessToMetalRough(vec3(f.diffuse), f.specular, f.glossiness);
  m.base_color = vec4(c.base, f.diffuse.a);
  m.metallic = c.metallic;
  m.roughness = c.roughness;
  m.f0 = vec3(0.04f);
  const TextureSlot diffuse = readTexture(doc, *sg, sp, "diffuseTexture");
  m.image = diffuse.image;
  m.image_uv = diffuse.uv;
  m.metallic_roughness = {};
  const TextureSlot sgt = readTexture(doc, *sg, sp, "specularGlossinessTexture");
  if (sgt.present() && !bakeSpecularGlossiness(doc, f, diffuse, sgt, m))
    doc.warn((sp / "specularGlossinessTexture").str() +
             ": is not converted texel by texel (not decoded, or unlike the diffuse texture); the factors' conversion is used");
}

void readMetallicRoughness(Doc& doc, const json& mat, const Ptr& at, MaterialData& m) {
  m.metallic = 1.0f;  // glTF's defaults, also without pbrMetallicRoughness
  m.roughness = 1.0f;
  const json* pbr = member(doc, mat, at, "pbrMetallicRoughness");
  if (!pbr) return;
  const Ptr pp = at / "pbrMetallicRoughness";
  m.base_color = factorsOf(doc, *pbr, pp, "baseColorFactor", vec4(1.0f), 4, 0.0, 1.0);
  m.metallic = factorOf(doc, *pbr, pp, "metallicFactor", 1.0, 0.0, 1.0);
  m.roughness = factorOf(doc, *pbr, pp, "roughnessFactor", 1.0, 0.0, 1.0);
  const TextureSlot base = readTexture(doc, *pbr, pp, "baseColorTexture");
  m.image = base.image;
  m.image_uv = base.uv;
  m.metallic_roughness = readTexture(doc, *pbr, pp, "metallicRoughnessTexture");
}

/// emissiveFactor (times KHR_materials_emissive_strength) and emissiveTexture.
void readEmission(Doc& doc, const json& mat, const Ptr& at, MaterialData& m) {
  vec3 e = vec3(factorsOf(doc, mat, at, "emissiveFactor", vec4(0.0f), 3, 0.0, 1.0));
  const json* ext = member(doc, mat, at, "extensions");
  if (const json* es = ext && ext->is_object() ? member(doc, *ext, at / "extensions", "KHR_materials_emissive_strength") : nullptr) {
    const Ptr ep = at / "extensions" / "KHR_materials_emissive_strength";
    if (!es->is_object()) fail(doc, ep, "is not an object");
    e *= factorOf(doc, *es, ep, "emissiveStrength", 1.0, 0.0, kMaxColorComponent);
  }
  m.emission = glm::clamp(e, vec3(0.0f), vec3(kMaxColorComponent));
  const TextureSlot tex = readTexture(doc, mat, at, "emissiveTexture");  // times the factor, as the specification says
  m.emission_image = tex.image;
  m.emission_uv = tex.uv;
}

/// normalTexture (with its scale) and occlusionTexture (with its strength).
void readNormalAndOcclusion(Doc& doc, const json& mat, const Ptr& at, MaterialData& m) {
  m.normal = readTexture(doc, mat, at, "normalTexture");
  if (const json* n = member(doc, mat, at, "normalTexture"))
    m.normal_scale = factorOf(doc, *n, at / "normalTexture", "scale", 1.0, -kMaxColorComponent, kMaxColorComponent);
  m.occlusion = readTexture(doc, mat, at, "occlusionTexture");
  if (const json* o = member(doc, mat, at, "occlusionTexture"))
    m.occlusion_strength = factorOf(doc, *o, at / "occlusionTexture", "strength", 1.0, 0.0, 1.0);
}

void readAlpha(Doc& doc, const json& mat, const Ptr& at, MaterialData& m) {
  const std::string mode = stringOf(doc, mat, at, "alphaMode", "OPAQUE");
  if (mode == "OPAQUE") m.alpha_mode = AlphaMode::opaque;
  else if (mode == "MASK") m.alpha_mode = AlphaMode::mask;
  else if (mode == "BLEND") m.alpha_mode = AlphaMode::blend;
  else fail(doc, at / "alphaMode", "alphaMode '" + mode + "' is not OPAQUE, MASK or BLEND");
  const double cutoff = numberOf(doc, mat, at, "alphaCutoff", 0.5);
  if (cutoff < 0.0) fail(doc, at / "alphaCutoff", "alphaCutoff is negative");
  m.alpha_cutoff = static_cast<float>(std::min(cutoff, 1.0));
  m.opacity = m.base_color.a;  // glTF's base colour alpha is coverage
}

/// KHR_materials_unlit; the material extensions read elsewhere pass; the others are warned.
void readExtensions(Doc& doc, const json& mat, const Ptr& at, MaterialData& m) {
  const json* ext = member(doc, mat, at, "extensions");
  if (!ext || !ext->is_object()) return;
  for (std::size_t i = 0; i < ext->size(); ++i) {
    const std::string_view key = ext->members()[i].key;
    if (key == "KHR_materials_pbrSpecularGlossiness" || key == "KHR_materials_emissive_strength") continue;
    if (key == "KHR_materials_unlit") {
      m.model = ShadingModel::constant;
      m.specular = vec3(0.0f);
      continue;
    }
    doc.warn((at / "extensions").str() + ": " + std::string(key) + " is not supported; it is ignored");
  }
}

MaterialData readMaterial(Doc& doc, const json& mat, const Ptr& at) {
  MaterialData m;
  m.name = stringOf(doc, mat, at, "name", "material" + at.str().substr(at.str().rfind('/') + 1));
  m.model = ShadingModel::blinn;
  readMetallicRoughness(doc, mat, at, m);
  readSpecularGlossiness(doc, mat, at, m);
  blinnPhongEquivalent(m);
  if (m.image >= 0) m.texture = doc.asset->images[static_cast<std::size_t>(m.image)].name;
  readEmission(doc, mat, at, m);
  readNormalAndOcclusion(doc, mat, at, m);
  readAlpha(doc, mat, at, m);
  m.double_sided = boolOf(doc, mat, at, "doubleSided", false);
  readExtensions(doc, mat, at, m);
  return m;
}

}  // namespace

void readMaterials(Doc& doc) {
  const json& mats = topArray(doc, "materials");
  for (std::size_t i = 0; i < mats.size(); ++i) doc.asset->materials.push_back(readMaterial(doc, mats[i], Ptr{} / "materials" / i));
}

}  // namespace ossa::gltf
