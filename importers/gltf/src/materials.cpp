// materials[] onto MaterialData: base colour factor and texture, alpha modes,
// emission, and metallic-roughness mapped to the nearest Blinn-Phong
// (docs/gltf.md "Materials").
#include <algorithm>
#include <cmath>

#include "gltf_internal.hpp"

namespace ossa::gltf {
namespace {

/// The image of a textureInfo (`key` of `obj`), or -1; warns about what is not drawn.
std::int32_t textureImage(Doc& doc, const json& obj, const Ptr& at, const char* key) {
  const json* info = member(doc, obj, at, key);
  if (!info) return -1;
  const Ptr ip = at / key;
  const json& textures = topArray(doc, "textures");
  const auto t = static_cast<std::size_t>(indexOf(doc, *info, ip, "index", textures.size(), "texture"));
  if (uintOf(doc, *info, ip, "texCoord", 0) != 0) doc.warn(ip.str() + ": texCoord other than 0 is not supported; TEXCOORD_0 is used");
  if (const json* ext = member(doc, *info, ip, "extensions")) {
    const json* tt = member(doc, *ext, ip / "extensions", "KHR_texture_transform");
    if (tt && !tt->is_object()) fail(doc, ip / "extensions" / "KHR_texture_transform", "is not an object");
    if (tt) doc.warn(ip.str() + ": KHR_texture_transform is not supported; the texture is drawn untransformed");
  }
  numberOf(doc, *info, ip, "scale", 1.0);
  numberOf(doc, *info, ip, "strength", 1.0);
  const Ptr tp = Ptr{} / "textures" / t;
  const std::int64_t src = indexOf(doc, textures[t], tp, "source", topArray(doc, "images").size(), "image", false);
  if (src < 0) doc.warn(tp.str() + ": a texture without a source (or only an extension's) is not drawn");
  return static_cast<std::int32_t>(src);
}

/// metallic-roughness onto Blinn-Phong: diffuse = base x (1 - metallic), specular = F0 =
/// mix(0.04, base, metallic) scaled by (1 - roughness) for the highlight's energy, and the
/// exponent of a Beckmann lobe of the same width, 2 / alpha^2 - 2 with alpha = roughness^2.
void mapMetallicRoughness(const vec4& base, float metallic, float roughness, MaterialData& m) {
  metallic = std::clamp(metallic, 0.0f, 1.0f);
  roughness = std::clamp(roughness, 0.0f, 1.0f);
  m.model = ShadingModel::blinn;
  m.base_color = vec4(vec3(base) * (1.0f - metallic) + vec3(base) * metallic * 0.5f, base.a);
  const vec3 f0 = glm::mix(vec3(0.04f), vec3(base), metallic);
  m.specular = glm::clamp(f0 * (1.0f - roughness), vec3(0.0f), vec3(1.0f));
  const float alpha = std::max(roughness * roughness, 1e-3f);
  m.shininess = std::clamp(2.0f / (alpha * alpha) - 2.0f, 1.0f, kMaxShininess);
}

/// KHR_materials_pbrSpecularGlossiness, read as its diffuse colour and texture (the base
/// colour) with specularFactor x glossinessFactor as the highlight; it replaces the metallic-
/// roughness reading, as the extension says a reader that knows it should.
void readSpecularGlossiness(Doc& doc, const json& mat, const Ptr& at, MaterialData& m) {
  const json* ext = member(doc, mat, at, "extensions");
  const json* sg = ext && ext->is_object() ? member(doc, *ext, at / "extensions", "KHR_materials_pbrSpecularGlossiness") : nullptr;
  if (!sg) return;
  const Ptr sp = at / "extensions" / "KHR_materials_pbrSpecularGlossiness";
  if (!sg->is_object()) fail(doc, sp, "is not an object");
  const auto d = numbersOf(doc, *sg, sp, "diffuseFactor", {1, 1, 1, 1}, 4);
  const auto f = numbersOf(doc, *sg, sp, "specularFactor", {1, 1, 1}, 3);
  const float gloss = std::clamp(static_cast<float>(numberOf(doc, *sg, sp, "glossinessFactor", 1.0)), 0.0f, 1.0f);
  m.model = ShadingModel::blinn;
  m.base_color = glm::clamp(vec4(d[0], d[1], d[2], d[3]), vec4(0.0f), vec4(1.0f));
  m.specular = glm::clamp(vec3(f[0], f[1], f[2]) * gloss, vec3(0.0f), vec3(1.0f));
  const float rough = 1.0f - gloss, alpha = std::max(rough * rough, 1e-3f);
  m.shininess = std::clamp(2.0f / (alpha * alpha) - 2.0f, 1.0f, kMaxShininess);
  m.image = textureImage(doc, *sg, sp, "diffuseTexture");
  if (sg->contains("specularGlossinessTexture")) textureImage(doc, *sg, sp, "specularGlossinessTexture");
  doc.warn(sp.str() + ": specular-glossiness is read as its diffuse colour and texture (the specular map is not drawn)");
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

void warnExtensions(Doc& doc, const json& mat, const Ptr& at, MaterialData& m) {
  const json* ext = member(doc, mat, at, "extensions");
  if (!ext || !ext->is_object()) return;
  for (std::size_t i = 0; i < ext->size(); ++i) {
    const std::string_view key = ext->members()[i].key;
    if (key == "KHR_materials_pbrSpecularGlossiness") continue;  // readSpecularGlossiness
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
  vec4 base(1.0f);
  float metallic = 1.0f, roughness = 1.0f;
  if (const json* pbr = member(doc, mat, at, "pbrMetallicRoughness")) {
    const Ptr pp = at / "pbrMetallicRoughness";
    const auto f = numbersOf(doc, *pbr, pp, "baseColorFactor", {1, 1, 1, 1}, 4);
    base = vec4(f[0], f[1], f[2], f[3]);
    metallic = static_cast<float>(numberOf(doc, *pbr, pp, "metallicFactor", 1.0));
    roughness = static_cast<float>(numberOf(doc, *pbr, pp, "roughnessFactor", 1.0));
    m.image = textureImage(doc, *pbr, pp, "baseColorTexture");
    if (pbr->contains("metallicRoughnessTexture")) doc.warn(pp.str() + ": metallicRoughnessTexture is not drawn; the factors are used");
  }
  mapMetallicRoughness(glm::clamp(base, vec4(0.0f), vec4(1.0f)), metallic, roughness, m);
  readSpecularGlossiness(doc, mat, at, m);
  if (m.image >= 0) m.texture = doc.asset->images[static_cast<std::size_t>(m.image)].name;
  const auto e = numbersOf(doc, mat, at, "emissiveFactor", {0, 0, 0}, 3);
  m.emission = glm::clamp(vec3(e[0], e[1], e[2]), vec3(0.0f), vec3(kMaxColorComponent));
  m.emission_image = textureImage(doc, mat, at, "emissiveTexture");  // times emissiveFactor, as the specification says
  for (const char* unused : {"normalTexture", "occlusionTexture"})
    if (mat.contains(unused)) {
      textureImage(doc, mat, at, unused);
      doc.warn(at.str() + ": " + unused + " is not drawn");
    }
  readAlpha(doc, mat, at, m);
  m.double_sided = boolOf(doc, mat, at, "doubleSided", false);
  warnExtensions(doc, mat, at, m);
  return m;
}

}  // namespace

void readMaterials(Doc& doc) {
  const json& mats = topArray(doc, "materials");
  for (std::size_t i = 0; i < mats.size(); ++i) doc.asset->materials.push_back(readMaterial(doc, mats[i], Ptr{} / "materials" / i));
}

}  // namespace ossa::gltf
