// Morph targets on the GPU: each morphed mesh's sparse deltas in a storage
// buffer (set 2), gathered per vertex by shaders/morph.glsl through a
// per-vertex range table. Meshes without targets bind one shared empty set.
#include <bit>
#include <cstring>

#include "gpu/resource_tables.hpp"
#include "gpu/staging_ring.hpp"

namespace ossa::gpu {

GpuMesh::~GpuMesh() {
  if (morph_set != VK_NULL_HANDLE && pool != VK_NULL_HANDLE) vkFreeDescriptorSets(device, pool, 1, &morph_set);
}

std::vector<std::uint32_t> packMorphs(const MeshData& mesh, std::span<const std::uint32_t> vertex_order) {
  const std::size_t n = mesh.positions.size();
  // The table is indexed by GPU vertex (gl_VertexIndex): MeshData vertex v is GPU vertex gpu[v].
  std::vector<std::uint32_t> gpu(vertex_order.empty() ? 0 : n);
  for (std::size_t i = 0; i < gpu.size(); ++i) gpu[vertex_order[i]] = static_cast<std::uint32_t>(i);
  const auto at = [&](std::uint32_t v) { return gpu.empty() ? v : gpu[v]; };
  std::vector<std::uint32_t> count(n, 0);
  for (const MorphTarget& t : mesh.morph_targets)
    for (std::uint32_t v : t.vertices) ++count[at(v)];
  const std::size_t table = (n + 1) / 2;  // uvec4s: two vertices each
  std::vector<std::uint32_t> first(n);
  std::size_t entries = table;
  for (std::size_t v = 0; v < n; ++v) {
    first[v] = static_cast<std::uint32_t>(entries);
    entries += 2 * count[v];
  }
  std::vector<std::uint32_t> words(4 * entries, 0);
  for (std::size_t v = 0; v < n; ++v) {
    words[4 * (v / 2) + 2 * (v % 2)] = first[v];
    words[4 * (v / 2) + 2 * (v % 2) + 1] = count[v];
  }
  std::vector<std::uint32_t> next = first;  // targets in order: each vertex's entries in target order
  for (const MorphTarget& t : mesh.morph_targets) {
    for (std::size_t i = 0; i < t.vertices.size(); ++i) {
      const std::uint32_t v = at(t.vertices[i]);
      std::uint32_t* e = &words[4 * next[v]];
      next[v] += 2;
      const vec3 dp = t.delta_positions[i], dn = t.delta_normals[i];
      const std::uint32_t w[8] = {std::bit_cast<std::uint32_t>(dp.x), std::bit_cast<std::uint32_t>(dp.y),
                                  std::bit_cast<std::uint32_t>(dp.z), static_cast<std::uint32_t>(t.channel),
                                  std::bit_cast<std::uint32_t>(dn.x), std::bit_cast<std::uint32_t>(dn.y),
                                  std::bit_cast<std::uint32_t>(dn.z), 0u};
      std::memcpy(e, w, sizeof w);
    }
  }
  return words;
}

namespace {

Result<VkDescriptorSet> morphSet(Device& dev, PipelineCache& pipes, const Buffer& buffer, const std::string& name) {
  auto set = pipes.allocateSet(pipes.morphSetLayout(), name + ".morph_set");
  if (!set) return set.error();
  const VkDescriptorBufferInfo info{buffer.buffer.get(), 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  w.dstSet = *set;
  w.dstBinding = 0;
  w.descriptorCount = 1;
  w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  w.pBufferInfo = &info;
  vkUpdateDescriptorSets(dev.get(), 1, &w, 0, nullptr);
  return *set;
}

}  // namespace

Status MeshTable::init(Device& dev, PipelineCache& pipes) {
  pipes_ = &pipes;
  auto e = std::make_unique<GpuMesh>();
  UploadGuard guard(dev.uploads());  // destroyed before e
  const std::uint32_t zero[4] = {0, 0, 0, 0};
  auto b = createBuffer(dev, sizeof zero, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false,
                        "ossa.morph.empty");
  if (!b) return b.error();
  e->morphs = std::move(*b);
  OSSA_TRY(uploadToBuffer(dev, e->morphs, zero, sizeof zero));
  auto set = morphSet(dev, pipes, e->morphs, "ossa.morph.empty");
  if (!set) return set.error();
  e->morph_set = *set;
  e->device = dev.get();
  e->pool = pipes.pool();
  empty_ = std::move(e);
  guard.done();
  return {};
}

Status MeshTable::addMorphs(Device& dev, const MeshData& mesh, GpuMesh& g, const std::string& name) {
  g.morph_set = empty_->morph_set;  // not owned: freed with the table
  if (mesh.morph_targets.empty()) return {};
  for (const MorphTarget& t : mesh.morph_targets) {
    if (t.channel < 0 || (!t.vertices.empty() && t.vertices.back() >= mesh.positions.size()) ||
        t.delta_positions.size() != t.vertices.size() || t.delta_normals.size() != t.vertices.size())
      return makeError(Errc::invalid_argument, "mesh '" + mesh.name + "' has an inconsistent morph target '" + t.name + "'");
    g.morph_channels = std::max(g.morph_channels, static_cast<std::uint32_t>(t.channel) + 1);
  }
  const std::vector<std::uint32_t> words = packMorphs(mesh, g.vertex_order);
  auto b = createBuffer(dev, words.size() * sizeof(std::uint32_t),
                        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false, name + ".morphs");
  if (!b) return b.error();
  g.morphs = std::move(*b);
  OSSA_TRY(uploadToBuffer(dev, g.morphs, words.data(), words.size() * sizeof(std::uint32_t)));
  auto set = morphSet(dev, *pipes_, g.morphs, name);
  if (!set) return set.error();
  g.morph_set = *set;
  g.device = dev.get();
  g.pool = pipes_->pool();
  return {};
}

}  // namespace ossa::gpu
