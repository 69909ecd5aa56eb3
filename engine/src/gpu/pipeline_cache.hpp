#pragma once
// PipelineCache: the descriptor-set layouts, the one pipeline layout every
// pipeline shares, the shader modules (its own and the programs passes add),
// the sampler and descriptor pool, and the graphics pipelines: one per
// (PipelineKey, render pass), built before a frame is recorded the first time a
// pass asks for it (require) and found while recording (no allocation).
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "gpu/device.hpp"
#include "gpu/pipeline_key.hpp"
#include "ossa/gpu/gpu.hpp"

namespace ossa::gpu {

class PipelineCache;
struct ShaderCode;

/// A program a pass adds with its own shaders (in its setup()): two-sided, opaque, drawn into
/// colour passes, its vertices from `vertex` (VertexSource::none: the shader makes them).
struct ProgramDesc {
  const char* name = "";  ///< for debug names
  const ShaderCode* vertex_code = nullptr;
  const ShaderCode* fragment_code = nullptr;
  VertexSource vertex = VertexSource::none;
  VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  bool depth_test = true;  ///< off: drawn over everything, depth neither tested nor written
};

/// The render pass a pass list draws into, with its sample count: the pipelines of a key are
/// built for it (PipelineCache::require) and looked up through it (get) while recording.
struct PipelineSet {
  VkRenderPass pass = VK_NULL_HANDLE;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  bool depth_only = false;  ///< no colour attachment (the shadow map)
  const char* tag = "";     ///< debug-name prefix
  const PipelineCache* cache = nullptr;
  /// `key` for this render pass: its sample count and depth-only flag, normalized.
  PipelineKey complete(PipelineKey key) const;
  /// The pipeline of `key` for this pass, or VK_NULL_HANDLE when it was not built (require) or is
  /// unsupported (write-back without vertexStores). A find on a reserved map: allocates nothing.
  VkPipeline get(PipelineKey key) const;
};

class PipelineCache {
 public:
  /// Layouts of sets 1 and 2, shader modules, sampler and descriptor pool. Set 0's layout and the
  /// pipeline layout wait for the passes' declarations (createFrameLayout).
  /// `eager`: forPass also builds the common keys (warm()), else each key waits for its first use.
  Status create(Device& dev, bool eager = false);
  /// Set 0's layout from the declared `bindings` (deriveFrameSetLayout) and the pipeline layout, once,
  /// after the passes are set up and before any pipeline is built; warms the sets made so far
  /// when the cache is eager.
  Status createFrameLayout(std::span<const VkDescriptorSetLayoutBinding> bindings);
  /// Set 0's bindings, as createFrameLayout made them.
  const std::vector<VkDescriptorSetLayoutBinding>& frameBindings() const { return set0_bindings_; }
  /// The set for `pass` drawing `samples` per pixel, made on the first call for it
  /// (and warmed with the common keys when the cache is eager).
  Result<const PipelineSet*> forPass(VkRenderPass pass, const char* tag, bool depth_only = false,
                                     VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT);
  /// Builds the pipeline of `key` for `set` unless it is built: called before recording a frame,
  /// so that PipelineSet::get finds it. On failure nothing is kept for the key.
  Status require(const PipelineSet& set, PipelineKey key);
  /// Adds a program (its shader modules now) and returns the key that draws with it; at most
  /// kMaxPrograms - Program::added of them.
  Result<PipelineKey> addProgram(const ProgramDesc& desc);
  /// Builds the keys a frame commonly draws with (every skinning method, culled or two-sided,
  /// opaque or blended, with and without shadows, and the added programs) for `set`.
  Status warm(const PipelineSet& set);
  /// The pipeline of `key` (complete for its set) for `pass`, or VK_NULL_HANDLE.
  VkPipeline find(VkRenderPass pass, PipelineKey key) const;
  /// Pipelines built so far (gpu_testing.hpp: a frame with the same draws as the last builds none).
  std::uint64_t builds() const { return builds_; }
  /// Drops the pipelines built for `pass` (before the pass is destroyed).
  void release(VkRenderPass pass);

  VkDescriptorSetLayout frameSetLayout() const { return set0_layout_.get(); }    ///< set 0: what the passes declared
  VkDescriptorSetLayout textureSetLayout() const { return set1_layout_.get(); }  ///< set 1: a material's textures
  VkDescriptorSetLayout morphSetLayout() const { return set2_layout_.get(); }    ///< set 2: a mesh's morph deltas
  VkPipelineLayout layout() const { return layout_.get(); }
  VkDescriptorPool pool() const { return pool_.get(); }
  VkSampler sampler() const { return sampler_.get(); }
  /// A descriptor set from the pool (freed with vkFreeDescriptorSets or the pool).
  Result<VkDescriptorSet> allocateSet(VkDescriptorSetLayout layout, const std::string& debug_name);

 private:
  Status createSetLayouts();
  Status createShaderModules();
  Result<Owned<VkPipeline>> build(PipelineKey key, VkRenderPass pass) const;

  /// A program added by a pass.
  struct AddedProgram {
    std::string name;
    Owned<VkShaderModule> vs, fs;
    PipelineKey key;  ///< its key at one sample
    VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    bool depth_test = true;
  };

  /// A pipeline's place in the map: its packed key and its render pass.
  struct Slot {
    std::uint32_t key = 0;
    VkRenderPass pass = VK_NULL_HANDLE;
    bool operator==(const Slot&) const = default;
  };
  struct SlotHash {
    std::size_t operator()(const Slot& s) const {
      return std::hash<std::uint64_t>()(reinterpret_cast<std::uintptr_t>(s.pass) * 0x9E3779B97F4A7C15ull ^ s.key);
    }
  };

  Device* dev_ = nullptr;
  bool eager_ = false;  ///< forPass warms the common keys
  Owned<VkDescriptorSetLayout> set0_layout_, set1_layout_, set2_layout_;
  Owned<VkPipelineLayout> layout_;
  std::vector<VkDescriptorSetLayoutBinding> set0_bindings_;
  Owned<VkDescriptorPool> pool_;
  Owned<VkSampler> sampler_;
  Owned<VkShaderModule> skinned_vs_, static_vs_, lit_fs_, shadow_cutout_fs_;
  std::vector<AddedProgram> programs_;  ///< programs_[i] is Program::added + i
  std::unordered_map<Slot, Owned<VkPipeline>, SlotHash> pipelines_;  ///< reserved at create: finds allocate nothing
  std::vector<std::unique_ptr<PipelineSet>> sets_;
  std::uint64_t builds_ = 0;
};

/// A render pass with one colour attachment of `color` (cleared, stored, left in
/// `final_layout`) and a D32 depth attachment (cleared, not stored). With `samples` > 1
/// the colour and depth attachments (0, 1) are multisampled, not stored, and the
/// subpass resolves colour into attachment 2 (single-sampled, stored, `final_layout`).
Result<Owned<VkRenderPass>> createColorDepthPass(const Device& dev, VkFormat color, VkImageLayout final_layout,
                                                 VkSampleCountFlagBits samples, const char* debug_name);

/// A target's colour + depth pass made anew (createColorDepthPass) with its pipelines
/// (`cache.forPass(..., tag, false, samples)`): the old pass's pipelines are given back and
/// both replace `pass` and `pipelines`. On failure both stay as they were.
Status replaceColorDepthPass(const Device& dev, PipelineCache& cache, VkFormat color, VkImageLayout final_layout,
                             VkSampleCountFlagBits samples, const char* debug_name, const char* tag,
                             Owned<VkRenderPass>& pass, const PipelineSet*& pipelines);

}  // namespace ossa::gpu
