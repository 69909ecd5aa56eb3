// Mesh and texture tables: creation, lookup by handle, destruction.
#include "gpu/resource_tables.hpp"

#include <cmath>
#include <cstring>

#include "gpu/staging_ring.hpp"
#include "ossa/gpu/gpu_types.hpp"

namespace ossa::gpu {
namespace {

/// MeshData to interleaved vertices; a mesh without joints/weights gets joint 0 weight 1.
std::vector<Vertex> toVertices(const MeshData& mesh, std::span<const vec4> colors) {
  std::vector<Vertex> verts(mesh.positions.size());
  for (std::size_t i = 0; i < verts.size(); ++i) {
    Vertex& v = verts[i];
    std::memcpy(v.position, &mesh.positions[i], sizeof(v.position));
    vec3 n = i < mesh.normals.size() ? mesh.normals[i] : vec3(0, 1, 0);
    std::memcpy(v.normal, &n, sizeof(v.normal));
    vec2 uv = i < mesh.uvs.size() ? mesh.uvs[i] : vec2(0);
    std::memcpy(v.uv, &uv, sizeof(v.uv));
    vec4 c = i < colors.size() ? glm::clamp(colors[i], 0.0f, 1.0f) : vec4(1.0f);
    for (int k = 0; k < 4; ++k) v.color[k] = static_cast<std::uint8_t>(std::lround(c[k] * 255.0f));
    if (i < mesh.joints.size() && i < mesh.weights.size()) {
      for (int k = 0; k < 4; ++k) {
        v.joints[k] = mesh.joints[i][k];
        v.weights[k] = static_cast<std::uint16_t>(std::lround(glm::clamp(mesh.weights[i][k], 0.0f, 1.0f) * 65535.0f));
      }
    } else {
      v.joints[0] = v.joints[1] = v.joints[2] = v.joints[3] = 0;
      v.weights[0] = 65535;
      v.weights[1] = v.weights[2] = v.weights[3] = 0;
    }
  }
  return verts;
}

}  // namespace

GpuTexture::~GpuTexture() {
  if (set != VK_NULL_HANDLE) vkFreeDescriptorSets(device, pool, 1, &set);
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
  std::vector<Vertex> verts = toVertices(mesh, colors);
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
  const std::uint8_t white[4] = {255, 255, 255, 255};
  auto w = make(white, 1, 1, "ossa.texture.white");
  if (!w) return w.error();
  white_ = std::move(*w);
  return {};
}

Result<TextureHandle> TextureTable::add(const std::uint8_t* rgba, std::uint32_t w, std::uint32_t h,
                                        const std::string& debug_name) {
  auto tex = make(rgba, w, h, debug_name);
  if (!tex) return tex.error();
  return TextureHandle{table_.add(std::move(*tex))};
}

Result<std::unique_ptr<GpuTexture>> TextureTable::make(const std::uint8_t* rgba, std::uint32_t w, std::uint32_t h,
                                                       const std::string& debug_name) {
  auto tex = std::make_unique<GpuTexture>();
  UploadGuard guard(dev_->uploads());  // destroyed before tex
  // Texels are sRGB-encoded colour: the sampler decodes them to linear (docs/rendering.md).
  constexpr VkFormat kFormat = VK_FORMAT_R8G8B8A8_SRGB;
  auto img = createImage(*dev_, w, h, kFormat,
                         VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                         VK_IMAGE_ASPECT_COLOR_BIT, debug_name, mipLevelsFor(*dev_, kFormat, w, h));
  if (!img) return img.error();
  tex->image = std::move(*img);
  OSSA_TRY(uploadToImage(*dev_, tex->image, rgba, VkDeviceSize(w) * h * 4));
  auto set = pipes_->allocateSet(pipes_->textureSetLayout(), debug_name + ".set");
  if (!set) return set.error();
  tex->set = *set;
  tex->device = dev_->get();
  tex->pool = pipes_->pool();
  VkDescriptorImageInfo ii{pipes_->sampler(), tex->image.view.get(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  write.dstSet = tex->set;
  write.dstBinding = 0;
  write.descriptorCount = 1;
  write.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  write.pImageInfo = &ii;
  vkUpdateDescriptorSets(dev_->get(), 1, &write, 0, nullptr);
  guard.done();
  return tex;
}

}  // namespace ossa::gpu
