// ossa inspect MODEL [--json]: what the importer read.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <vector>
#include <nlohmann/json.hpp>

#include "app.hpp"

namespace ossa::app {

namespace {

/// One texture slot: its image's name and the coordinates it reads; null when it has no image.
nlohmann::json slotJson(const ModelAsset& a, std::int32_t image, const TextureMapping& uv) {
  using nlohmann::json;
  if (image < 0 || std::size_t(image) >= a.images.size()) return nullptr;
  const TextureTransform& t = uv.transform;
  return {{"image", a.images[std::size_t(image)].name}, {"tex_coord", uv.tex_coord}, {"offset", {t.offset.x, t.offset.y}},
          {"rotation", t.rotation}, {"scale", {t.scale.x, t.scale.y}}};
}

/// The metallic-roughness parameters and the five texture slots.
void pbrJson(const ModelAsset& a, const MaterialData& m, nlohmann::json& mj) {
  mj["metallic"] = m.metallic;
  mj["roughness"] = m.roughness;
  mj["f0"] = {m.f0.r, m.f0.g, m.f0.b};
  mj["normal_scale"] = m.normal_scale;
  mj["occlusion_strength"] = m.occlusion_strength;
  mj["textures"] = {{"base_color", slotJson(a, m.image, m.image_uv)},
                    {"metallic_roughness", slotJson(a, m.metallic_roughness.image, m.metallic_roughness.uv)},
                    {"normal", slotJson(a, m.normal.image, m.normal.uv)},
                    {"occlusion", slotJson(a, m.occlusion.image, m.occlusion.uv)},
                    {"emission", slotJson(a, m.emission_image, m.emission_uv)}};
}

nlohmann::json materialJson(const ModelAsset& a, const MaterialData& m) {
  using nlohmann::json;
  json mj;
  mj["name"] = m.name;
  mj["base_color"] = {m.base_color.r, m.base_color.g, m.base_color.b, m.base_color.a};
  mj["texture"] = m.texture.empty() ? json(nullptr) : json(m.texture);
  mj["model"] = shadingModelName(m.model);
  mj["specular"] = {m.specular.r, m.specular.g, m.specular.b};
  mj["shininess"] = m.shininess;
  mj["emission"] = {m.emission.r, m.emission.g, m.emission.b};
  mj["opacity"] = m.opacity;
  mj["alpha_mode"] = alphaModeName(m.alpha_mode);
  mj["alpha_cutoff"] = m.alpha_cutoff;
  mj["double_sided"] = m.double_sided;
  const bool emits = m.emission_image >= 0 && std::size_t(m.emission_image) < a.images.size();
  mj["emission_texture"] = emits ? json(a.images[std::size_t(m.emission_image)].name) : json(nullptr);
  pbrJson(a, m, mj);
  return mj;
}

nlohmann::json toJson(const ModelAsset& a) {
  using nlohmann::json;
  json j;
  j["format"] = a.format;
  j["path"] = a.path.string();
  j["up_axis"] = a.up_axis;
  j["unit_meter"] = a.unit_meter;
  j["meshes"] = json::array();
  for (const MeshData& m : a.meshes) {
    json mj;
    mj["name"] = m.name;
    mj["vertices"] = m.vertexCount();
    mj["triangles"] = m.triangleCount();
    mj["source_positions"] = m.source_positions;
    mj["material"] = m.material >= 0 && static_cast<std::size_t>(m.material) < a.materials.size()
                         ? json(a.materials[static_cast<std::size_t>(m.material)].name)
                         : json(nullptr);
    mj["skinned"] = m.skinned();
    mj["max_influences"] = m.max_influences;
    mj["joints"] = m.skin.joints.size();
    mj["morph_targets"] = json::array();
    for (const MorphTarget& t : m.morph_targets)
      mj["morph_targets"].push_back({{"name", t.name}, {"channel", t.channel}, {"vertices", t.vertices.size()}});
    j["meshes"].push_back(mj);
  }
  json sk;
  std::size_t joints = 0;
  json names = json::array(), parents = json::array();
  for (std::size_t i = 0; i < a.skeleton.size(); ++i) {
    if (a.skeleton.is_joint[i]) ++joints;
    names.push_back(a.skeleton.names[i]);
    parents.push_back(a.skeleton.parents[i]);
  }
  sk["joints"] = joints;
  sk["nodes"] = a.skeleton.size();
  sk["names"] = names;
  sk["parents"] = parents;
  j["skeleton"] = sk;
  j["morph_channels"] = json::array();
  for (const MorphChannel& c : a.morph_channels) j["morph_channels"].push_back({{"name", c.name}, {"default_weight", c.default_weight}});
  j["clips"] = json::array();
  for (const ClipData& c : a.clips) {
    json wt = json::array();
    for (const WeightTrack& w : c.weight_tracks) wt.push_back({{"name", w.name}, {"channel", w.channel}, {"keys", w.weights.times.size()}});
    j["clips"].push_back({{"name", c.name}, {"start", c.start}, {"end", c.end}, {"channels", c.tracks.size()},
                          {"weight_tracks", std::move(wt)}});
  }
  j["materials"] = json::array();
  for (const MaterialData& m : a.materials) j["materials"].push_back(materialJson(a, m));
  j["images"] = json::array();
  for (const ImageData& im : a.images)
    j["images"].push_back({{"name", im.name}, {"uri", im.uri}, {"found", im.found}, {"width", im.width},
                           {"height", im.height}, {"source_width", im.source_width}, {"source_height", im.source_height},
                           {"file_bytes", im.file_bytes}, {"decoded_bytes", im.decodedBytes()}});
  j["warnings"] = a.warnings;
  return j;
}

/// " normal (uv1, transformed)": a slot that has an image, with the set and whether it is transformed.
void printSlot(const char* name, std::int32_t image, const TextureMapping& uv) {
  if (image < 0) return;
  std::printf(" %s (uv%d%s)", name, uv.tex_coord, uv.transform.identity() ? "" : ", transformed");
}

/// The third line: metallic-roughness parameters and the texture slots.
void printPbr(const MaterialData& m) {
  std::printf("  %-24s metallic %.2f  roughness %.2f  f0 (%.3f %.3f %.3f)", "", double(m.metallic), double(m.roughness),
              double(m.f0.r), double(m.f0.g), double(m.f0.b));
  if (m.normal.present()) std::printf("  normal scale %.2f", double(m.normal_scale));
  if (m.occlusion.present()) std::printf("  occlusion strength %.2f", double(m.occlusion_strength));
  const bool any = m.image >= 0 || m.emission_image >= 0 || m.metallic_roughness.present() || m.normal.present() || m.occlusion.present();
  if (any) std::printf("  textures:");
  printSlot("base_color", m.image, m.image_uv);
  printSlot("metallic_roughness", m.metallic_roughness.image, m.metallic_roughness.uv);
  printSlot("normal", m.normal.image, m.normal.uv);
  printSlot("occlusion", m.occlusion.image, m.occlusion.uv);
  printSlot("emission", m.emission_image, m.emission_uv);
  std::printf("\n");
}

/// Three lines: model, colour and texture; then lighting and alpha; then the PBR parameters and texture slots.
void printMaterial(const MaterialData& m) {
  std::printf("  %-24s %-8s colour (%.2f %.2f %.2f %.2f)%s%s\n", m.name.c_str(), shadingModelName(m.model),
              double(m.base_color.r), double(m.base_color.g), double(m.base_color.b), double(m.base_color.a),
              m.texture.empty() ? "" : "  texture ", m.texture.c_str());
  std::printf("  %-24s ", "");
  if (m.model == ShadingModel::phong || m.model == ShadingModel::blinn)
    std::printf("specular (%.2f %.2f %.2f) shininess %g  ", double(m.specular.r), double(m.specular.g),
                double(m.specular.b), double(m.shininess));
  std::printf("emission (%.2f %.2f %.2f)  opacity %.2f  %s", double(m.emission.r), double(m.emission.g),
              double(m.emission.b), double(m.opacity), alphaModeName(m.alpha_mode));
  if (m.alpha_mode == AlphaMode::mask) std::printf(" (cutoff %.2f)", double(m.alpha_cutoff));
  if (m.double_sided) std::printf("  double-sided");
  if (m.emission_image >= 0) std::printf("  emission texture");
  std::printf("\n");
  printPbr(m);
}

void printHuman(const ModelAsset& a) {
  std::printf("%s (%s, %s, unit %g m)\n", a.path.string().c_str(), a.format.c_str(), a.up_axis.c_str(),
              double(a.unit_meter));
  std::printf("meshes: %zu\n", a.meshes.size());
  for (const MeshData& m : a.meshes)
    std::printf("  %-32s %7zu vertices %7zu triangles  %s, max %d influences, %zu joints\n", m.name.c_str(),
                m.vertexCount(), m.triangleCount(), m.skinned() ? "skinned" : "static", m.max_influences,
                m.skin.joints.size());
  for (const MeshData& m : a.meshes) {
    if (m.morph_targets.empty()) continue;
    std::printf("morph targets of %s: %zu\n", m.name.c_str(), m.morph_targets.size());
    for (const MorphTarget& t : m.morph_targets)
      std::printf("  %-32s %7zu vertices touched, default weight %g\n", t.name.c_str(), t.vertices.size(),
                  double(a.morph_channels[static_cast<std::size_t>(t.channel)].default_weight));
  }
  std::size_t joints = 0;
  for (std::size_t i = 0; i < a.skeleton.size(); ++i) joints += a.skeleton.is_joint[i] ? 1 : 0;
  std::printf("skeleton: %zu joints, %zu nodes\n", joints, a.skeleton.size());
  // Parents come before children, so depths accumulate in one pass; the indent is capped
  // so that absurdly deep hierarchies print in linear space.
  std::vector<int> depth(a.skeleton.size(), 0);
  for (std::size_t i = 0; i < a.skeleton.size(); ++i) {
    const int p = a.skeleton.parents[i];
    depth[i] = p >= 0 ? depth[static_cast<std::size_t>(p)] + 1 : 0;
    const int indent = std::min(depth[i], 32) * 2;
    std::printf("  %*s%s%s\n", indent, "", a.skeleton.names[i].c_str(), a.skeleton.is_joint[i] ? "" : " (node)");
  }
  std::printf("clips: %zu\n", a.clips.size());
  for (const ClipData& c : a.clips) {
    std::printf("  %-24s %8.3f .. %8.3f s  %zu channels, %zu weight tracks\n", c.name.c_str(), double(c.start),
                double(c.end), c.tracks.size(), c.weight_tracks.size());
    for (const WeightTrack& w : c.weight_tracks)
      std::printf("    weight %-24s %zu keys\n", w.name.c_str(), w.weights.times.size());
  }
  std::printf("materials: %zu\n", a.materials.size());
  for (const MaterialData& m : a.materials) printMaterial(m);
  std::printf("images: %zu\n", a.images.size());
  for (const ImageData& im : a.images)
    std::printf("  %-24s %s  %s, %llu bytes in the file, %zu decoded\n", im.name.c_str(), im.uri.c_str(),
                im.found ? "found" : "NOT FOUND", static_cast<unsigned long long>(im.file_bytes),
                static_cast<std::size_t>(im.decodedBytes()));
  std::printf("warnings: %zu\n", a.warnings.size());
  for (const std::string& w : a.warnings) std::printf("  %s\n", w.c_str());
}

}  // namespace

int runInspect(const std::string& path, bool json, const ImportOptions& options) {
  // Sizes are reported, pixels never looked at: read image headers only.
  ImportOptions o = options;
  o.decode_images = false;
  auto asset = importModel(path, o);
  if (!asset) return fail(describe(asset.error()));
  if (json) {
    std::printf("%s\n", toJson(*asset).dump(2).c_str());
  } else {
    printHuman(*asset);
  }
  return 0;
}

}  // namespace ossa::app
