// Materials: <material> -> <instance_effect> -> the profile_COMMON technique
// (constant, lambert, phong, blinn): diffuse colour or texture (1.4 sampler2D/
// surface/init_from, 1.5 instance_image, or a direct image id), specular,
// shininess, emission, <transparent>/<transparency>, and from those and the
// texture's alpha channel the alpha mode. The rules are in docs/collada.md
// ("Materials"); hostile values are warnings with a fallback, never errors.
#include "collada_internal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace ossa::collada {
namespace {

/// An effect being read: where its <newparam>s are, and the label for messages.
struct EffectScope {
  pugi::xml_node effect;
  pugi::xml_node profile;  ///< <profile_COMMON>
  std::string label;       ///< "material 'x'"
};

/// What <transparent>/<transparency> say about a material.
struct Coverage {
  bool declared = false;  ///< the technique has <transparent> or <transparency>
  float opacity = 1.0f;   ///< by the COLLADA formulas, in [0, 1]
};

/// COLLADA's <transparent opaque="..."> modes (A_ZERO and RGB_ONE are 1.5's).
enum class OpaqueMode : std::uint8_t { a_one, rgb_zero, a_zero, rgb_one };

/// What a texture's alpha channel holds.
enum class TextureAlpha : std::uint8_t { unknown, opaque, binary, smooth };

constexpr float kOpaque = 1.0f - 0.5f / 255.0f;  ///< opacity at least this is opaque
constexpr float kInvisible = 0.5f / 255.0f;      ///< opacity at most this is invisible
constexpr std::uint8_t kAlphaClear = 12;         ///< texels with alpha <= this (~0.05) are clear
constexpr std::uint8_t kAlphaSolid = 243;        ///< texels with alpha >= this (~0.95) are solid
constexpr std::size_t kSoftEdgePercent = 10;     ///< binary: at most this % of the non-solid texels are partial

std::string num(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", static_cast<double>(v));
  return buf;
}

/// A warning at `node`: "FILE:LINE: ELEMENT: material 'x': message".
void warnAt(Doc& doc, pugi::xml_node node, const EffectScope& s, const std::string& message) {
  doc.warn(doc.error(node, Errc::invalid_data, s.label + ": " + message).str());
}

pugi::xml_node findNewparam(pugi::xml_node effect, pugi::xml_node profile, std::string_view sid) {
  for (pugi::xml_node scope : {profile, effect})
    for (pugi::xml_node np : childrenNamed(scope, "newparam"))
      if (sid == attr(np, "sid").value()) return np;
  return {};
}

/// The image element a <texture texture="..."> names, or an empty node.
pugi::xml_node textureImage(Doc& doc, pugi::xml_node effect, pugi::xml_node profile, std::string_view texture) {
  pugi::xml_node np = findNewparam(effect, profile, texture);
  if (np) {
    pugi::xml_node sampler = np.child("sampler2D");
    if (!sampler) return {};
    if (pugi::xml_node ii = sampler.child("instance_image")) return doc.byId(attr(ii, "url").value());
    std::string surfaceSid = trimmedText(sampler.child("source"));
    pugi::xml_node snp = findNewparam(effect, profile, surfaceSid);
    if (pugi::xml_node surface = snp.child("surface")) {
      pugi::xml_node init = surface.child("init_from");
      std::string id = init.child("ref") ? trimmedText(init.child("ref")) : trimmedText(init);
      return doc.byId(id);
    }
    return {};
  }
  pugi::xml_node direct = doc.byId(texture);  // some exporters name the image directly
  return direct && std::strcmp(direct.name(), "image") == 0 ? direct : pugi::xml_node();
}

// ---- values ------------------------------------------------------------------

/// The element holding a value's numbers: `holder`'s <color>/<float> (`direct`),
/// or the value of the <newparam> its <param ref="..."> names. Empty when absent.
pugi::xml_node valueElement(Doc& doc, const EffectScope& s, pugi::xml_node holder, const char* direct) {
  if (pugi::xml_node d = childNamed(holder, direct)) return d;
  pugi::xml_node param = childNamed(holder, "param");
  if (!param) return {};
  pugi::xml_node np = findNewparam(s.effect, s.profile, attrValue(param, "ref"));
  for (pugi::xml_node v = np.first_child(); v; v = v.next_sibling())
    if (nameIs(v.name(), "float") || nameIs(v.name(), "float3") || nameIs(v.name(), "float4")) return v;
  warnAt(doc, param, s, std::string("<param ref=\"") + attrValue(param, "ref") + "\"> names no <newparam> with a value");
  return {};
}

/// The min..max numbers of `holder`'s value into `out`; false when absent or
/// unreadable (a warning then says that `fallback` is used).
bool readNumbers(Doc& doc, const EffectScope& s, pugi::xml_node holder, const char* direct, std::size_t min,
                 std::size_t max, std::vector<float>& out, const std::string& fallback) {
  pugi::xml_node value = valueElement(doc, s, holder, direct);
  if (!value) return false;
  const std::string what = std::string("<") + holder.name() + ">";
  if (Status st = parseFloats(doc, value, -1, out); !st.ok()) {
    Error e = st.error();
    e.message = s.label + ": " + what + ": " + e.message + "; " + fallback + " is used";
    doc.warn(e.str());
    return false;
  }
  if (out.size() < min || out.size() > max) {
    warnAt(doc, value, s, what + " holds " + std::to_string(out.size()) + " numbers, not " + std::to_string(min) +
                              (min == max ? "" : " or " + std::to_string(max)) + "; " + fallback + " is used");
    return false;
  }
  return true;
}

/// `holder`'s RGBA colour (3 numbers: alpha 1), or `fallback` (named `name` in warnings).
vec4 readColor(Doc& doc, const EffectScope& s, pugi::xml_node holder, vec4 fallback, const std::string& name) {
  std::vector<float> v;
  if (!holder || !readNumbers(doc, s, holder, "color", 3, 4, v, name)) return fallback;
  return vec4(v[0], v[1], v[2], v.size() == 4 ? v[3] : 1.0f);
}

/// `holder`'s number, or `fallback`.
float readFloat(Doc& doc, const EffectScope& s, pugi::xml_node holder, float fallback) {
  std::vector<float> v;
  if (!holder || !readNumbers(doc, s, holder, "float", 1, 1, v, num(fallback))) return fallback;
  return v[0];
}

/// `v` clamped into [lo, hi], with a warning at `at` when that changes it.
float clampValue(Doc& doc, const EffectScope& s, pugi::xml_node at, float v, float lo, float hi) {
  const float c = std::clamp(v, lo, hi);
  if (c != v)
    warnAt(doc, at, s, std::string("<") + at.name() + "> " + num(v) + " is outside " + num(lo) + ".." + num(hi) +
                           "; " + num(c) + " is used");
  return c;
}

/// Each of `v`'s first `n` components clamped into [lo, hi], with one warning when that changes it.
vec4 clampColor(Doc& doc, const EffectScope& s, pugi::xml_node at, vec4 v, int n, float lo, float hi) {
  vec4 c = v;
  for (int k = 0; k < n; ++k) c[k] = std::clamp(v[k], lo, hi);
  if (c != v)
    warnAt(doc, at, s, std::string("<") + at.name() + "> has components outside " + num(lo) + ".." + num(hi) +
                           "; they are clamped");
  return c;
}

/// A colour that has no texture form in MaterialData: a <texture> there is a warning.
vec3 readPlainColor(Doc& doc, const EffectScope& s, pugi::xml_node holder) {
  if (pugi::xml_node tex = childNamed(holder, "texture"))
    warnAt(doc, tex, s, std::string("a texture in <") + holder.name() + "> is not supported; black is used");
  const vec4 c = readColor(doc, s, holder, vec4(0.0f, 0.0f, 0.0f, 1.0f), "black");
  return vec3(clampColor(doc, s, holder, c, 3, 0.0f, kMaxColorComponent));
}

/// <shininess> as a Blinn-Phong exponent (a <phong> exponent times 4).
float readShininess(Doc& doc, const EffectScope& s, pugi::xml_node holder, ShadingModel model) {
  const float fallback = MaterialData{}.shininess;  // a Blinn-Phong exponent already
  std::vector<float> n;
  if (!holder || !readNumbers(doc, s, holder, "float", 1, 1, n, num(fallback))) return fallback;
  const float v = n[0];
  if (v < 0.0f) {
    warnAt(doc, holder, s, "<shininess> " + num(v) + " is negative; " + num(fallback) + " is used");
    return fallback;
  }
  const float exponent = model == ShadingModel::phong ? 4.0f * v : v;
  if (exponent > kMaxShininess) {
    warnAt(doc, holder, s, "<shininess> " + num(v) + " is above the largest exponent; " + num(kMaxShininess) + " is used");
    return kMaxShininess;
  }
  return exponent;
}

// ---- surface -----------------------------------------------------------------

/// The technique element (<phong>, <lambert>, <blinn> or <constant>) and its model.
pugi::xml_node shadingElement(pugi::xml_node technique, ShadingModel& model) {
  struct Kind {
    const char* name;
    ShadingModel model;
  };
  for (Kind k : {Kind{"phong", ShadingModel::phong}, Kind{"lambert", ShadingModel::lambert},
                 Kind{"blinn", ShadingModel::blinn}, Kind{"constant", ShadingModel::constant}}) {
    if (pugi::xml_node n = childNamed(technique, k.name)) {
      model = k.model;
      return n;
    }
  }
  return {};
}

/// What a <texture> element names: its <image> and that image's index in asset.images.
struct TextureRef {
  pugi::xml_node image;    ///< empty when the texture names no image
  std::int32_t index = -1;
  bool drawable = false;   ///< the image was found (or images are not loaded)
};

/// Resolves `tex` (a <texture>); when it names no image, warns "<what> 'x' names no image;
/// <fallback>" and returns an empty reference.
TextureRef readTexture(Doc& doc, const EffectScope& s, pugi::xml_node tex, ModelAsset& asset, ImageIndex& images,
                       const char* what, const char* fallback) {
  const std::string t = attrValue(tex, "texture");
  TextureRef ref;
  ref.image = textureImage(doc, s.effect, s.profile, t);
  if (!ref.image) {
    doc.warn(s.label + ": " + what + " '" + t + "' names no image; " + fallback);
    return ref;
  }
  ref.index = imageFor(doc, ref.image, asset, images);
  ref.drawable = asset.images[static_cast<std::size_t>(ref.index)].found || !doc.options->load_images;
  return ref;
}

/// base_color and image from `holder` (<diffuse>, or <emission> for constant);
/// returns the texture's <image> element (empty when none).
pugi::xml_node readBaseColor(Doc& doc, const EffectScope& s, pugi::xml_node holder, ModelAsset& asset,
                             ImageIndex& images, MaterialData& md) {
  md.base_color = readColor(doc, s, holder, vec4(1.0f), "white");
  pugi::xml_node tex = childNamed(holder, "texture");
  if (!tex) return {};
  const TextureRef ref = readTexture(doc, s, tex, asset, images, "texture", "the material keeps its colour");
  if (!ref.image) return {};
  const ImageData& img = asset.images[static_cast<std::size_t>(ref.index)];
  md.texture = img.uri.empty() ? img.name : img.uri;
  md.image = ref.drawable ? ref.index : -1;
  return ref.image;
}

/// A lit model's <emission>: a colour, or a texture (emission_image, emitted as it is: the
/// colour is white; a texture whose image is missing emits nothing, the image's own warning
/// says why).
void readEmission(Doc& doc, const EffectScope& s, pugi::xml_node holder, ModelAsset& asset, ImageIndex& images,
                  MaterialData& md) {
  pugi::xml_node tex = childNamed(holder, "texture");
  if (!tex) {
    md.emission = readPlainColor(doc, s, holder);
    return;
  }
  const TextureRef ref = readTexture(doc, s, tex, asset, images, "emission texture", "the material emits nothing");
  if (!ref.drawable) return;
  md.emission_image = ref.index;
  md.emission = vec3(1.0f);
}

/// Specular, shininess and emission of a lit model (constant's emission is its base colour).
void readLighting(Doc& doc, const EffectScope& s, pugi::xml_node shading, ModelAsset& asset, ImageIndex& images,
                  MaterialData& md) {
  if (md.model == ShadingModel::constant) return;
  readEmission(doc, s, childNamed(shading, "emission"), asset, images, md);
  if (md.model == ShadingModel::lambert) return;
  md.specular = readPlainColor(doc, s, childNamed(shading, "specular"));
  md.shininess = readShininess(doc, s, childNamed(shading, "shininess"), md.model);
}

// ---- transparency ------------------------------------------------------------

OpaqueMode opaqueMode(Doc& doc, const EffectScope& s, pugi::xml_node transparent) {
  const std::string_view v = attrValue(transparent, "opaque");
  if (v.empty() || v == "A_ONE") return OpaqueMode::a_one;
  if (v == "RGB_ZERO") return OpaqueMode::rgb_zero;
  if (v == "A_ZERO") return OpaqueMode::a_zero;
  if (v == "RGB_ONE") return OpaqueMode::rgb_one;
  warnAt(doc, transparent, s, "opaque=\"" + std::string(v) + "\" is not A_ONE, RGB_ZERO, A_ZERO or RGB_ONE; A_ONE is used");
  return OpaqueMode::a_one;
}

/// The <transparent> value that is fully opaque in `mode` (at transparency 1).
vec4 opaqueValue(OpaqueMode mode) {
  return mode == OpaqueMode::a_one || mode == OpaqueMode::rgb_one ? vec4(1.0f) : vec4(0.0f);
}

/// COLLADA 1.4.1/1.5 (profile_COMMON, "transparent"): the weight of the
/// surface's colour over the framebuffer's. RGB modes use the luminance.
float opacityOf(OpaqueMode mode, vec4 t, float transparency) {
  const float luminance = 0.212671f * t.r + 0.715160f * t.g + 0.072169f * t.b;
  switch (mode) {
    case OpaqueMode::a_one: return t.a * transparency;
    case OpaqueMode::rgb_zero: return 1.0f - luminance * transparency;
    case OpaqueMode::a_zero: return 1.0f - t.a * transparency;
    case OpaqueMode::rgb_one: return luminance * transparency;
  }
  return 1.0f;
}

/// The <transparent> value: its colour, clamped to [0, 1]. A texture is the
/// diffuse texture's alpha with A_ONE (its per-texel part is texture alpha, so
/// the value here is white); any other texture is read as opaque (warning).
vec4 transparentValue(Doc& doc, const EffectScope& s, pugi::xml_node tr, OpaqueMode mode, pugi::xml_node base_image) {
  if (!tr) return vec4(1.0f);  // <transparency> alone: A_ONE over white, opacity = transparency
  if (pugi::xml_node tex = childNamed(tr, "texture")) {
    pugi::xml_node image = textureImage(doc, s.effect, s.profile, attrValue(tex, "texture"));
    if (image && image == base_image && mode == OpaqueMode::a_one) return vec4(1.0f);
    warnAt(doc, tex, s, "a <transparent> texture other than the diffuse texture with opaque=\"A_ONE\" is not supported; "
                        "it is read as opaque");
    return opaqueValue(mode);
  }
  const vec4 c = readColor(doc, s, tr, opaqueValue(mode), "an opaque value");
  return clampColor(doc, s, tr, c, 4, 0.0f, 1.0f);
}

Coverage readCoverage(Doc& doc, const EffectScope& s, pugi::xml_node shading, pugi::xml_node base_image) {
  pugi::xml_node tr = childNamed(shading, "transparent");
  pugi::xml_node ty = childNamed(shading, "transparency");
  Coverage c;
  if (!tr && !ty) return c;
  c.declared = true;
  const float transparency = ty ? clampValue(doc, s, ty, readFloat(doc, s, ty, 1.0f), 0.0f, 1.0f) : 1.0f;
  const OpaqueMode mode = tr ? opaqueMode(doc, s, tr) : OpaqueMode::a_one;
  c.opacity = std::clamp(opacityOf(mode, transparentValue(doc, s, tr, mode, base_image), transparency), 0.0f, 1.0f);
  return c;
}

/// ColladaMaya and the FBX COLLADA exporter write transparency as 1 - opacity
/// (<transparency>0</transparency> on opaque surfaces). When no material that
/// declares transparency comes out opaque by the formulas and one comes out
/// invisible, the file is read that way: each such opacity becomes 1 - opacity.
void applyInvertedConvention(Doc& doc, std::vector<Coverage>& coverage) {
  bool invisible = false;
  for (const Coverage& c : coverage) {
    if (c.declared && c.opacity >= kOpaque) return;
    invisible = invisible || (c.declared && c.opacity <= kInvisible);
  }
  if (!invisible) return;
  for (Coverage& c : coverage)
    if (c.declared) c.opacity = 1.0f - c.opacity;
  doc.warn("by the COLLADA formulas, <transparent>/<transparency> leave no material opaque and make some invisible: "
           "the file is read with the inverted convention of ColladaMaya and the FBX exporter (opacity = 1 - the formula's)");
}

// ---- alpha mode --------------------------------------------------------------

TextureAlpha classifyAlpha(const ImageData& img) {
  if (!img.found) return TextureAlpha::unknown;
  std::size_t clear = 0, partial = 0;
  for (std::size_t i = 3; i < img.rgba.size(); i += 4) {
    const std::uint8_t a = img.rgba[i];
    if (a <= kAlphaClear)
      ++clear;
    else if (a < kAlphaSolid)
      ++partial;
  }
  if (clear + partial == 0) return TextureAlpha::opaque;
  return partial * 100 <= (clear + partial) * kSoftEdgePercent ? TextureAlpha::binary : TextureAlpha::smooth;
}

AlphaMode alphaModeOf(float opacity, TextureAlpha texture) {
  if (opacity < kOpaque || texture == TextureAlpha::smooth) return AlphaMode::blend;
  return texture == TextureAlpha::binary ? AlphaMode::mask : AlphaMode::opaque;
}

/// Opacity and alpha mode of every material, once all are read (the convention is the document's).
void decideAlpha(Doc& doc, std::vector<Coverage>& coverage, ModelAsset& asset) {
  applyInvertedConvention(doc, coverage);
  std::unordered_map<std::int32_t, TextureAlpha> seen;
  for (std::size_t i = 0; i < asset.materials.size(); ++i) {
    MaterialData& md = asset.materials[i];
    TextureAlpha texture = TextureAlpha::unknown;
    if (md.image >= 0) {
      auto [it, fresh] = seen.try_emplace(md.image, TextureAlpha::unknown);
      if (fresh) it->second = classifyAlpha(asset.images[static_cast<std::size_t>(md.image)]);
      texture = it->second;
    }
    md.opacity = coverage[i].opacity;
    md.alpha_mode = alphaModeOf(md.opacity, texture);
  }
}

// ---- materials ---------------------------------------------------------------

/// A <double_sided>1</double_sided> in an <extra> technique of the effect, its profile or
/// the profile's technique (3ds Max's MAX3D, Blender's and SketchUp's GOOGLEEARTH).
bool doubleSided(const EffectScope& s) {
  for (pugi::xml_node holder : {s.effect, s.profile, childNamed(s.profile, "technique")})
    for (pugi::xml_node extra : childrenNamed(holder, "extra"))
      for (pugi::xml_node technique : childrenNamed(extra, "technique")) {
        const std::string_view v = childNamed(technique, "double_sided").text().as_string();
        if (v == "1" || v == "true") return true;
      }
  return false;
}

/// The metallic-roughness parameters of a profile_COMMON technique (docs/collada.md,
/// "Materials: onto metallic-roughness"). Metallic 0: COLLADA has no metals. phong and
/// blinn: the Blinn-Phong exponent n (a <phong> exponent already times 4) as the GGX
/// lobe of the same width, alpha = sqrt(2 / (n + 2)), roughness = sqrt(alpha) in
/// [kMinRoughness, 1]; f0 = 0.08 x specular (the Disney mapping: specular 0.5 is the
/// common dielectric 0.04), each component in [0.02, 0.08] (water to bright gems), so
/// a white specular gives 0.08. lambert, constant, and phong or blinn with a black
/// specular (no highlight: drawn as its lambert): roughness 1 and f0 0.04 (kept, as
/// MaterialData's defaults).
void convertToPbr(MaterialData& md) {
  constexpr float kMinRoughness = 0.045f, kMinF0 = 0.02f, kMaxF0 = 0.08f;
  md.metallic = 0.0f;
  if (md.model != ShadingModel::phong && md.model != ShadingModel::blinn) return;
  if (md.specular == vec3(0.0f)) return;
  const float alpha = std::sqrt(2.0f / (md.shininess + 2.0f));
  md.roughness = std::clamp(std::sqrt(alpha), kMinRoughness, 1.0f);
  md.f0 = glm::clamp(md.specular * kMaxF0, vec3(kMinF0), vec3(kMaxF0));
}

/// One material's effect into `md`; returns what it says about transparency.
Coverage readEffect(Doc& doc, pugi::xml_node effect, ModelAsset& asset, ImageIndex& images, MaterialData& md) {
  EffectScope s{effect, childNamed(effect, "profile_COMMON"), "material '" + md.name + "'"};
  pugi::xml_node shading = shadingElement(childNamed(s.profile, "technique"), md.model);
  if (!shading) return {};
  const bool unlit = md.model == ShadingModel::constant;
  pugi::xml_node image = readBaseColor(doc, s, childNamed(shading, unlit ? "emission" : "diffuse"), asset, images, md);
  readLighting(doc, s, shading, asset, images, md);
  convertToPbr(md);
  md.double_sided = doubleSided(s);
  return readCoverage(doc, s, shading, image);
}

}  // namespace

std::unordered_map<const void*, std::int32_t> readMaterials(Doc& doc, ModelAsset& asset) {
  std::unordered_map<const void*, std::int32_t> index;
  ImageIndex images;
  std::vector<Coverage> coverage;
  for (pugi::xml_node lib : childrenNamed(doc.root, "library_materials")) {
    for (pugi::xml_node mat : childrenNamed(lib, "material")) {
      MaterialData md;
      md.name = attrValue(mat, "name");
      if (md.name.empty()) md.name = attrValue(mat, "id");
      pugi::xml_node effect = doc.byId(attrValue(childNamed(mat, "instance_effect"), "url"));
      if (!effect)
        doc.warn("material '" + md.name + "' has no effect in the file; it is white");
      coverage.push_back(effect ? readEffect(doc, effect, asset, images, md) : Coverage{});
      index.emplace(mat.internal_object(), static_cast<std::int32_t>(asset.materials.size()));
      asset.materials.push_back(std::move(md));
    }
  }
  decideAlpha(doc, coverage, asset);
  return index;
}

}  // namespace ossa::collada
