// Mesh and texture tables: creation, lookup by handle, destruction.
#include "gpu/resource_tables.hpp"

#include <cmath>
#include <cstring>

#include "gpu/staging_ring.hpp"
#include "ossa/gpu/gpu_types.hpp"

namespace ossa::gpu {
namespace {

/// Attribute `a` of vertex i as up to four floats: the mesh's value, or the default where
/// the mesh has none (a mesh without joints/weights gets joint 0 weight 1).
vec4 sourceOf(const MeshData& mesh, std::span<const vec4> colors, VertexAttribute a, std::size_t i) {
  const bool skin = i < mesh.joints.size() && i < mesh.weights.size();
  switch (a) {
    case VertexAttribute::position: return vec4(mesh.positions[i], 0.0f);
    case VertexAttribute::normal: return vec4(i < mesh.normals.size() ? mesh.normals[i] : vec3(0, 1, 0), 0.0f);
    case VertexAttribute::uv: return vec4(i < mesh.uvs.size() ? mesh.uvs[i] : vec2(0.0f), 0.0f, 0.0f);
    case VertexAttribute::color: return i < colors.size() ? colors[i] : vec4(1.0f);
    case VertexAttribute::joints: return skin ? vec4(mesh.joints[i]) : vec4(0.0f);
    case VertexAttribute::weights: return skin ? mesh.weights[i] : vec4(1, 0, 0, 0);
    case VertexAttribute::uv1: return vec4(i < mesh.uvs1.size() ? mesh.uvs1[i] : vec2(0.0f), 0.0f, 0.0f);
    case VertexAttribute::tangent: return i < mesh.tangents.size() ? mesh.tangents[i] : vec4(1, 0, 0, 1);
  }
  return vec4(0.0f);
}

/// Stores `v` at `dst` as `f` (normalized formats clamp and round to nearest).
void encode(VertexFormat f, vec4 v, std::uint8_t* dst) {
  auto put = [dst](const auto* src, std::size_t bytes) { std::memcpy(dst, src, bytes); };
  auto quantize = [](float x, float lo, float scale) { return std::lround(glm::clamp(x, lo, 1.0f) * scale); };
  switch (f) {
    case VertexFormat::float32x2: case VertexFormat::float32x3: {
      const float c[3] = {v.x, v.y, v.z};
      return put(c, vertexFormatSize(f));
    }
    case VertexFormat::unorm8x4: {
      std::uint8_t c[4];
      for (int k = 0; k < 4; ++k) c[k] = static_cast<std::uint8_t>(quantize(v[k], 0.0f, 255.0f));
      return put(c, sizeof(c));
    }
    case VertexFormat::uint16x4: case VertexFormat::unorm16x4: case VertexFormat::snorm16x4: {
      std::uint16_t c[4];
      for (int k = 0; k < 4; ++k)
        c[k] = f == VertexFormat::uint16x4    ? static_cast<std::uint16_t>(v[k])
               : f == VertexFormat::unorm16x4 ? static_cast<std::uint16_t>(quantize(v[k], 0.0f, 65535.0f))
                                              : static_cast<std::uint16_t>(static_cast<std::int16_t>(quantize(v[k], -1.0f, 32767.0f)));
      return put(c, sizeof(c));
    }
  }
}

}  // namespace

std::vector<Vertex> interleaveVertices(const MeshData& mesh, std::span<const vec4> colors) {
  std::vector<Vertex> verts(mesh.positions.size());
  for (std::size_t i = 0; i < verts.size(); ++i) {
    auto* bytes = reinterpret_cast<std::uint8_t*>(&verts[i]);
    for (const VertexAttributeDesc& a : kVertexAttributes) encode(a.format, sourceOf(mesh, colors, a.id, i), bytes + a.offset);
  }
  return verts;
}

namespace {

/// Checks `levels` against a mesh of `vertices` vertices: a vertex order that is a
/// permutation, ranges inside the indices, indices below `vertices`.
Status checkLevels(const MeshLevels& levels, std::size_t vertices, const std::string& name) {
  const std::string where = "mesh '" + name + "': ";
  if (levels.levels.empty()) return makeError(Errc::invalid_argument, where + "no levels of detail");
  for (const IndexRange& r : levels.levels)
    if (std::uint64_t(r.first) + r.count > levels.indices.size() || r.count % 3 != 0)
      return makeError(Errc::invalid_argument, where + "a level of detail reaches past its indices");
  for (std::uint32_t idx : levels.indices)
    if (idx >= vertices) return makeError(Errc::invalid_argument, where + "a level of detail has an index past its vertices");
  if (levels.vertex_order.empty()) return {};
  if (levels.vertex_order.size() != vertices)
    return makeError(Errc::invalid_argument, where + "the vertex order does not have one entry per vertex");
  std::vector<bool> seen(vertices, false);
  for (std::uint32_t v : levels.vertex_order) {
    if (v >= vertices || seen[v]) return makeError(Errc::invalid_argument, where + "the vertex order is not a permutation");
    seen[v] = true;
  }
  return {};
}

}  // namespace

Result<MeshHandle> MeshTable::add(Device& dev, const MeshData& mesh, std::span<const vec4> colors,
                                     const MeshLevels* levels) {
  if (mesh.positions.empty() || mesh.indices.empty())
    return makeError(Errc::invalid_argument, "mesh '" + mesh.name + "' has no vertices or no triangles");
  std::vector<Vertex> verts = interleaveVertices(mesh, colors);
  for (std::uint32_t idx : mesh.indices)
    if (idx >= verts.size())
      return makeError(Errc::invalid_argument, "mesh '" + mesh.name + "' has an index past its vertices");
  if (levels) OSSA_TRY(checkLevels(*levels, verts.size(), mesh.name));
  auto g = std::make_unique<GpuMesh>();
  UploadGuard guard(dev.uploads());  // destroyed before g
  if (levels && !levels->vertex_order.empty()) {
    std::vector<Vertex> ordered(verts.size());
    for (std::size_t i = 0; i < verts.size(); ++i) ordered[i] = verts[levels->vertex_order[i]];
    verts = std::move(ordered);
    g->vertex_order = levels->vertex_order;
  }
  const std::vector<std::uint32_t>& indices = levels ? levels->indices : mesh.indices;
  if (levels) g->levels = levels->levels;
  else g->levels = {IndexRange{0, static_cast<std::uint32_t>(mesh.indices.size())}};
  const std::string n = "ossa.mesh." + mesh.name;
  auto vb = createBuffer(dev, verts.size() * sizeof(Vertex),
                         VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false, n + ".vertices");
  if (!vb) return vb.error();
  g->vertices = std::move(*vb);
  OSSA_TRY(uploadToBuffer(dev, g->vertices, verts.data(), verts.size() * sizeof(Vertex)));
  auto ib = createBuffer(dev, indices.size() * sizeof(std::uint32_t),
                         VK_BUFFER_USAGE_INDEX_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false, n + ".indices");
  if (!ib) return ib.error();
  g->indices = std::move(*ib);
  OSSA_TRY(uploadToBuffer(dev, g->indices, indices.data(), indices.size() * sizeof(std::uint32_t)));
  g->vertex_count = static_cast<std::uint32_t>(verts.size());
  g->index_count = g->levels[0].count;
  OSSA_TRY(addMorphs(dev, mesh, *g, n));
  guard.done();
  return MeshHandle{table_.add(std::move(g))};
}

Status TextureTable::init(Device& dev, PipelineCache& pipes) {
  dev_ = &dev;
  pipes_ = &pipes;
  const std::uint8_t white[4] = {255, 255, 255, 255}, flat[4] = {128, 128, 255, 255};
  const char* names[kMaterialSlots] = {"base_color", "metallic_roughness", "normal", "occlusion", "emission"};
  for (std::size_t s = 0; s < kMaterialSlots; ++s) {
    const auto slot = static_cast<MaterialSlot>(s);
    const bool colour = slot == MaterialSlot::base_color || slot == MaterialSlot::emission;
    auto t = make(slot == MaterialSlot::normal ? flat : white, 1, 1, std::string("ossa.texture.default.") + names[s],
                  colour ? TextureEncoding::srgb : TextureEncoding::linear);
    if (!t) return t.error();
    defaults_[s] = std::move(*t);
  }
  return {};
}

Result<TextureHandle> TextureTable::add(const std::uint8_t* rgba, std::uint32_t w, std::uint32_t h,
                                        const std::string& debug_name, TextureEncoding encoding) {
  auto tex = make(rgba, w, h, debug_name, encoding);
  if (!tex) return tex.error();
  return TextureHandle{table_.add(std::move(*tex))};
}

Result<std::unique_ptr<GpuTexture>> TextureTable::make(const std::uint8_t* rgba, std::uint32_t w, std::uint32_t h,
                                                       const std::string& debug_name, TextureEncoding encoding) {
  auto tex = std::make_unique<GpuTexture>();
  UploadGuard guard(dev_->uploads());  // destroyed before tex
  // Colour texels are sRGB-encoded: the sampler decodes them to linear (docs/rendering.md).
  const VkFormat format = encoding == TextureEncoding::srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM;
  auto img = createImage(*dev_, w, h, format,
                         VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                         VK_IMAGE_ASPECT_COLOR_BIT, debug_name, mipLevelsFor(*dev_, format, w, h));
  if (!img) return img.error();
  tex->image = std::move(*img);
  OSSA_TRY(uploadToImage(*dev_, tex->image, rgba, VkDeviceSize(w) * h * 4));
  guard.done();
  return tex;
}

TextureTable::Key TextureTable::keyOf(const DrawItem& d) {
  return {d.texture.id, d.maps.metallic_roughness.id, d.maps.normal.id, d.maps.occlusion.id, d.emission_texture.id};
}

Result<VkDescriptorSet> TextureTable::materialSet(const DrawItem& d) const {
  const Key key = keyOf(d);
  if (auto it = sets_.find(key); it != sets_.end()) return it->second;
  for (std::uint32_t id : key)
    if (id != 0 && !table_.find(id)) return makeError(Errc::invalid_argument, "draw with an invalid or destroyed texture");
  auto set = makeSet(key);
  if (!set) return set.error();
  sets_.emplace(key, *set);
  return *set;
}

VkDescriptorSet TextureTable::madeMaterialSet(const DrawItem& d) const {
  auto it = sets_.find(keyOf(d));
  return it != sets_.end() ? it->second : VK_NULL_HANDLE;
}

Result<VkDescriptorSet> TextureTable::makeSet(const Key& key) const {
  auto set = pipes_->allocateSet(pipes_->textureSetLayout(), "ossa.material_set");
  if (!set) return set.error();
  VkDescriptorImageInfo ii[kMaterialSlots];
  VkWriteDescriptorSet w[kMaterialSlots];
  for (std::uint32_t s = 0; s < kMaterialSlots; ++s) {
    const GpuTexture* t = key[s] != 0 ? table_.find(key[s]) : defaults_[s].get();
    ii[s] = {pipes_->sampler(), t->image.view.get(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    w[s] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w[s].dstSet = *set;
    w[s].dstBinding = s;
    w[s].descriptorCount = 1;
    w[s].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    w[s].pImageInfo = &ii[s];
  }
  vkUpdateDescriptorSets(dev_->get(), kMaterialSlots, w, 0, nullptr);
  return *set;
}

bool TextureTable::destroy(TextureHandle h) {
  if (!table_.find(h.id)) return false;
  std::erase_if(sets_, [&](const auto& entry) {
    if (std::find(entry.first.begin(), entry.first.end(), h.id) == entry.first.end()) return false;
    VkDescriptorSet set = entry.second;
    vkFreeDescriptorSets(dev_->get(), pipes_->pool(), 1, &set);
    return true;
  });
  return table_.destroy(h.id);
}

}  // namespace ossa::gpu
