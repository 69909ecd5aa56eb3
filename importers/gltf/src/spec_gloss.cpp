// KHR_materials_pbrSpecularGlossiness converted to metallic-roughness: the
// extension's own conversion (the Khronos sample "convert-between-workflows"),
// on the factors, and texel by texel when the file has a specularGlossinessTexture
// (docs/gltf.md "Materials").
#include <algorithm>
#include <cmath>

#include "gltf_internal.hpp"

namespace ossa::gltf {
namespace {

constexpr float kDielectric = 0.04f;

/// sqrt(0.299 r^2 + 0.587 g^2 + 0.114 b^2), the brightness the conversion compares.
float perceivedBrightness(const vec3& c) { return std::sqrt(0.299f * c.r * c.r + 0.587f * c.g * c.g + 0.114f * c.b * c.b); }

/// The metallic value whose mix of a dielectric (F0 0.04) and a metal reflects like `specular`.
float solveMetallic(float diffuse, float specular, float one_minus_specular_strength) {
  if (specular < kDielectric) return 0.0f;
  const float a = kDielectric;
  const float b = diffuse * one_minus_specular_strength / (1.0f - kDielectric) + specular - 2.0f * kDielectric;
  const float c = kDielectric - specular;
  const float d = std::max(b * b - 4.0f * a * c, 0.0f);
  return std::clamp((-b + std::sqrt(d)) / (2.0f * a), 0.0f, 1.0f);
}

float srgbToLinear(std::uint8_t v) {
  const float c = float(v) / 255.0f;
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

std::uint8_t linearToSrgb(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  const float s = c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
  return static_cast<std::uint8_t>(std::lround(s * 255.0f));
}

vec3 texelSrgb(const ImageData& img, std::size_t i) {
  return vec3(srgbToLinear(img.rgba[4 * i]), srgbToLinear(img.rgba[4 * i + 1]), srgbToLinear(img.rgba[4 * i + 2]));
}

bool drawable(const ImageData& img) { return img.found && !img.header_only && !img.rgba.empty(); }

/// The image of `slot` when it can be baked from: decoded and of `like`'s size (when given).
const ImageData* bakeable(const Doc& doc, const TextureSlot& slot, const ImageData* like) {
  if (!slot.present()) return nullptr;
  const ImageData& img = doc.asset->images[static_cast<std::size_t>(slot.image)];
  if (!drawable(img) || (like && (img.width != like->width || img.height != like->height))) return nullptr;
  return &img;
}

bool sameMapping(const TextureMapping& a, const TextureMapping& b) {
  return a.tex_coord == b.tex_coord && a.transform.offset == b.transform.offset && a.transform.rotation == b.transform.rotation &&
         a.transform.scale == b.transform.scale;
}

/// A new image of `from`'s name (with `suffix`) and sizes, holding `rgba`; returns its index.
/// `from` must not be one of the images: the push may move them.
std::int32_t addImage(Doc& doc, const ImageData& from, const char* suffix, std::vector<std::uint8_t> rgba) {
  ImageData img;
  img.name = from.name + suffix;
  img.resolved = from.resolved;
  img.found = true;
  img.width = from.width;
  img.height = from.height;
  img.source_width = from.source_width;
  img.source_height = from.source_height;
  img.rgba = std::move(rgba);
  doc.asset->images.push_back(std::move(img));
  return static_cast<std::int32_t>(doc.asset->images.size() - 1);
}

}  // namespace

MetalRough specularGlossinessToMetalRough(const vec3& diffuse, const vec3& specular, float glossiness) {
  constexpr float kEpsilon = 1e-6f;
  MetalRough out;
  const float one_minus = 1.0f - std::max({specular.r, specular.g, specular.b});
  out.metallic = solveMetallic(perceivedBrightness(diffuse), perceivedBrightness(specular), one_minus);
  const vec3 from_diffuse = diffuse * (one_minus / (1.0f - kDielectric) / std::max(1.0f - out.metallic, kEpsilon));
  const vec3 from_specular = (specular - vec3(kDielectric * (1.0f - out.metallic))) * (1.0f / std::max(out.metallic, kEpsilon));
  out.base = glm::clamp(glm::mix(from_diffuse, from_specular, out.metallic * out.metallic), vec3(0.0f), vec3(1.0f));
  out.roughness = std::clamp(1.0f - glossiness, 0.0f, 1.0f);
  return out;
}

bool bakeSpecularGlossiness(Doc& doc, const SpecGlossFactors& f, const TextureSlot& diffuse, const TextureSlot& sg, MaterialData& m) {
  const ImageData* sgi = bakeable(doc, sg, nullptr);
  const ImageData* di = bakeable(doc, diffuse, sgi);
  if (!sgi || (diffuse.present() && (!di || !sameMapping(diffuse.uv, sg.uv)))) return false;
  const std::size_t texels = std::size_t(sgi->width) * std::size_t(sgi->height);
  std::uint64_t used = 2 * 4 * std::uint64_t(texels);
  for (const ImageData& img : doc.asset->images) used += img.decodedBytes();
  const std::uint64_t budget = doc.options->max_texture_memory;
  if (budget && used > budget) return false;
  std::vector<std::uint8_t> base(4 * texels), mr(4 * texels);
  for (std::size_t i = 0; i < texels; ++i) {
    const vec3 d = vec3(f.diffuse) * (di ? texelSrgb(*di, i) : vec3(1.0f));
    const vec3 s = f.specular * texelSrgb(*sgi, i);  // RGB: sRGB specular; A: linear glossiness
    const MetalRough c = specularGlossinessToMetalRough(d, s, f.glossiness * float(sgi->rgba[4 * i + 3]) / 255.0f);
    for (int k = 0; k < 3; ++k) base[4 * i + std::size_t(k)] = linearToSrgb(c.base[k]);
    base[4 * i + 3] = static_cast<std::uint8_t>(std::lround(f.diffuse.a * (di ? float(di->rgba[4 * i + 3]) : 255.0f)));
    mr[4 * i + 0] = 255;  // (R unused; glTF packs occlusion there)
    mr[4 * i + 1] = static_cast<std::uint8_t>(std::lround(c.roughness * 255.0f));
    mr[4 * i + 2] = static_cast<std::uint8_t>(std::lround(c.metallic * 255.0f));
    mr[4 * i + 3] = 255;
  }
  ImageData from;  // the header of the specular-glossiness image (the pushes below may move it)
  from.name = sgi->name;
  from.resolved = sgi->resolved;
  from.width = sgi->width;
  from.height = sgi->height;
  from.source_width = sgi->source_width;
  from.source_height = sgi->source_height;
  m.image = addImage(doc, from, "#base_color", std::move(base));
  m.metallic_roughness = {addImage(doc, from, "#metallic_roughness", std::move(mr)), sg.uv};
  m.image_uv = sg.uv;
  m.base_color = vec4(1.0f, 1.0f, 1.0f, 1.0f);  // the factors are in the texels; the alpha too
  m.metallic = m.roughness = 1.0f;
  return true;
}

}  // namespace ossa::gltf
