#pragma once
// Resource tables: the meshes and textures a Gpu holds, addressed by typed
// handles (ossa/core/handles.hpp). A handle's id packs a slot index (low 24
// bits, plus one) and the slot's generation (high 8 bits), so a handle to a
// destroyed resource is refused instead of reaching whatever reuses its slot.
// destroy() frees the GPU memory at once: the caller first makes sure no
// frame in flight uses it (Gpu waits for the device).
#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "gpu/buffers.hpp"
#include "gpu/pipeline_cache.hpp"

namespace ossa::gpu {

struct GpuMesh {
  Buffer vertices;
  Buffer indices;
  std::uint32_t vertex_count = 0;
  std::uint32_t index_count = 0;
  Buffer morphs;                               ///< set 2: the mesh's morph deltas (morph_buffer.cpp); none without targets
  VkDescriptorSet morph_set = VK_NULL_HANDLE;  ///< set 2: its own with targets, else the table's empty one
  std::uint32_t morph_channels = 0;            ///< 1 + the largest channel its targets name (0: no targets)
  VkDevice device = VK_NULL_HANDLE;            ///< with `pool`: frees an own morph_set
  VkDescriptorPool pool = VK_NULL_HANDLE;
  GpuMesh() = default;
  GpuMesh(const GpuMesh&) = delete;
  GpuMesh& operator=(const GpuMesh&) = delete;
  ~GpuMesh();
  std::vector<IndexRange> levels;           ///< levels of detail in `indices`, level 0 first (never empty)
  std::vector<std::uint32_t> vertex_order;  ///< GPU vertex i is MeshData vertex vertex_order[i]; empty: the same
  /// The index range of level `lod`, the last level past the end.
  const IndexRange& level(std::uint32_t lod) const { return levels[std::min<std::size_t>(lod, levels.size() - 1)]; }
};

/// The set-2 words of a mesh's morph targets (std430 uvec4[]): per vertex
/// pair one uvec4 (first entry, count) x 2, then per vertex its entries in
/// target order, two uvec4 each: (delta position bits, channel), (delta normal bits, 0).
/// Indexed by GPU vertex: GPU vertex i is MeshData vertex vertex_order[i] (empty: the same numbering).
std::vector<std::uint32_t> packMorphs(const MeshData& mesh, std::span<const std::uint32_t> vertex_order = {});

struct GpuTexture {
  Image image;
};

/// Slots of T with generations and a free list. Lookups never allocate.
template <class T>
class Table {
 public:
  /// Stores `item`, returns its handle id (never 0).
  std::uint32_t add(std::unique_ptr<T> item) {
    std::uint32_t index;
    if (!free_.empty()) {
      index = free_.back();
      free_.pop_back();
    } else {
      index = static_cast<std::uint32_t>(slots_.size());
      slots_.emplace_back();
    }
    slots_[index].item = std::move(item);
    ++live_;
    return (std::uint32_t(slots_[index].generation) << 24) | (index + 1);
  }
  /// The item of `id`, or nullptr when `id` is 0, out of range or destroyed.
  T* find(std::uint32_t id) const {
    const std::uint32_t index = (id & 0xFFFFFFu) - 1;
    if (id == 0 || index >= slots_.size()) return nullptr;
    const Slot& s = slots_[index];
    return s.generation == (id >> 24) ? s.item.get() : nullptr;
  }
  /// Destroys the item of `id`; false when there is none.
  bool destroy(std::uint32_t id) {
    if (!find(id)) return false;
    Slot& s = slots_[(id & 0xFFFFFFu) - 1];
    s.item.reset();
    s.generation = static_cast<std::uint8_t>(s.generation + 1);
    free_.push_back((id & 0xFFFFFFu) - 1);
    --live_;
    return true;
  }
  std::uint32_t live() const { return live_; }
  void clear() {
    slots_.clear();
    free_.clear();
    live_ = 0;
  }

 private:
  struct Slot {
    std::unique_ptr<T> item;
    std::uint8_t generation = 0;
  };
  std::vector<Slot> slots_;
  std::vector<std::uint32_t> free_;
  std::uint32_t live_ = 0;
};

/// Meshes: vertex and index buffers in the Vertex format (gpu_types.hpp).
class MeshTable {
 public:
  /// Creates the shared empty set 2 (drawn by meshes without morph targets).
  Status init(Device& dev, PipelineCache& pipes);
  Result<MeshHandle> add(Device& dev, const MeshData& mesh, std::span<const vec4> colors, const MeshLevels* levels);
  const GpuMesh* find(MeshHandle h) const { return table_.find(h.id); }
  bool destroy(MeshHandle h) { return table_.destroy(h.id); }
  std::uint32_t live() const { return table_.live(); }
  void clear() {
    table_.clear();
    empty_.reset();
  }

 private:
  Status addMorphs(Device& dev, const MeshData& mesh, GpuMesh& g, const std::string& name);
  PipelineCache* pipes_ = nullptr;
  std::unique_ptr<GpuMesh> empty_;  ///< owns the empty morph buffer and set
  Table<GpuMesh> table_;
};

/// Textures: RGBA8 sampled images (sRGB colour or linear data), and the set-1 material sets
/// that draws bind: one per combination of the five slots' textures (MaterialSlot order), made
/// on a frame's first draw of it and freed with any of its textures. A slot without a texture
/// binds its default 1x1 texture: white (sRGB for colour, linear for metallic-roughness and
/// occlusion) or the flat normal (0.5, 0.5, 1).
class TextureTable {
 public:
  Status init(Device& dev, PipelineCache& pipes);
  Result<TextureHandle> add(const std::uint8_t* rgba, std::uint32_t w, std::uint32_t h, const std::string& debug_name,
                            TextureEncoding encoding = TextureEncoding::srgb);
  /// The texture of `h`, the white one for a null handle, nullptr for a stale or unknown one.
  const GpuTexture* find(TextureHandle h) const { return h ? table_.find(h.id) : defaults_[0].get(); }
  /// The material set of `d`'s textures, made on first use; an error names a stale or unknown texture.
  Result<VkDescriptorSet> materialSet(const DrawItem& d) const;
  /// The material set materialSet(d) made (VK_NULL_HANDLE before): no allocation, for recording.
  VkDescriptorSet madeMaterialSet(const DrawItem& d) const;
  bool destroy(TextureHandle h);
  std::uint32_t live() const { return table_.live(); }
  std::size_t materialSets() const { return sets_.size(); }
  void clear() {
    sets_.clear();  // their pool goes with the PipelineCache
    table_.clear();
    for (auto& d : defaults_) d.reset();
  }

 private:
  using Key = std::array<std::uint32_t, kMaterialSlots>;  ///< the slots' texture ids (0: the default)
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      std::size_t h = 0;
      for (std::uint32_t id : k) h = h * 0x9E3779B97F4A7C15ull + id;
      return h;
    }
  };
  static Key keyOf(const DrawItem& d);
  Result<std::unique_ptr<GpuTexture>> make(const std::uint8_t* rgba, std::uint32_t w, std::uint32_t h,
                                           const std::string& debug_name, TextureEncoding encoding);
  Result<VkDescriptorSet> makeSet(const Key& key) const;
  Device* dev_ = nullptr;
  PipelineCache* pipes_ = nullptr;
  std::array<std::unique_ptr<GpuTexture>, kMaterialSlots> defaults_;  ///< per MaterialSlot
  Table<GpuTexture> table_;
  mutable std::unordered_map<Key, VkDescriptorSet, KeyHash> sets_;
};

}  // namespace ossa::gpu
