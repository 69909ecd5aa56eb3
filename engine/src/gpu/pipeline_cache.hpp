#pragma once
// PipelineCache: the descriptor-set layouts, the one pipeline layout every
// pipeline shares, the shader modules, the sampler and descriptor pool, and
// the graphics pipelines — built once per render pass they draw into and
// looked up by kind while recording (no allocation after the first frame).
#include <array>
#include <memory>
#include <vector>

#include "gpu/device.hpp"
#include "ossa/gpu/gpu.hpp"

namespace ossa::gpu {

/// Which pipeline a pass draws with.
enum class PipelineKind : std::uint8_t {
  skinned,          ///< skinned.vert + lit.frag, back faces culled
  skinned_two_sided,
  statics,          ///< static.vert + lit.frag, back faces culled
  statics_two_sided,
  lines,            ///< line.vert + line.frag, no depth test
  write_back,       ///< skinned.vert with WRITE_BACK, points, rasterizer discard (needs vertexStores)
  ground,           ///< ground.vert + ground.frag: the ground square, no vertex buffer
  background,       ///< background.vert + background.frag: the environment behind everything, no depth test
  shadow_skinned,   ///< depth-only passes: skinned.vert with SHADOW, no fragment stage, depth bias
  shadow_static,    ///< depth-only passes: static.vert with SHADOW
  shadow_skinned_cutout,  ///< the two above with shadow_cutout.frag: mask and blended materials drop their
  shadow_static_cutout,   ///< transparent texels from the shadow map
  skinned_shadowed,  ///< the four mesh kinds above with RECEIVE_SHADOWS (frames with FrameDesc::shadows)
  skinned_two_sided_shadowed,
  statics_shadowed,
  statics_two_sided_shadowed,
  blend_skinned,    ///< the blend pass: two-sided, depth test on, depth write off, alpha blending
  blend_static,
  blend_skinned_shadowed,  ///< the two above with RECEIVE_SHADOWS
  blend_static_shadowed,
  count
};

/// The mesh pipeline for a draw: skinned or static, culled or two-sided, receiving shadows or not.
inline PipelineKind meshPipeline(bool skinned, bool cull, bool shadows) {
  const int k = (skinned ? 0 : 2) + (cull ? 0 : 1);
  return static_cast<PipelineKind>(k + (shadows ? static_cast<int>(PipelineKind::skinned_shadowed) : 0));
}

/// The blend pass's pipeline for a draw: skinned or static, receiving shadows or not.
inline PipelineKind blendPipeline(bool skinned, bool shadows) {
  return static_cast<PipelineKind>(static_cast<int>(PipelineKind::blend_skinned) + (skinned ? 0 : 1) + (shadows ? 2 : 0));
}

/// The shadow pass's pipeline for a draw: skinned or static, alpha-tested (mask and blended materials) or not.
inline PipelineKind shadowPipeline(bool skinned, bool cutout) {
  if (cutout) return skinned ? PipelineKind::shadow_skinned_cutout : PipelineKind::shadow_static_cutout;
  return skinned ? PipelineKind::shadow_skinned : PipelineKind::shadow_static;
}

/// The kinds drawn into the depth-only shadow pass.
inline bool isShadowKind(PipelineKind k) {
  return k == PipelineKind::shadow_skinned || k == PipelineKind::shadow_static ||
         k == PipelineKind::shadow_skinned_cutout || k == PipelineKind::shadow_static_cutout;
}

/// The kinds that run skinned.vert (and so have dual-quaternion variants).
inline bool usesSkinnedVert(PipelineKind k) {
  return k == PipelineKind::skinned || k == PipelineKind::skinned_two_sided || k == PipelineKind::write_back ||
         k == PipelineKind::shadow_skinned || k == PipelineKind::shadow_skinned_cutout ||
         k == PipelineKind::skinned_shadowed ||
         k == PipelineKind::skinned_two_sided_shadowed || k == PipelineKind::blend_skinned ||
         k == PipelineKind::blend_skinned_shadowed;
}

/// Every pipeline for one render pass (colour + depth, or the depth-only shadow pass) at its sample count.
struct PipelineSet {
  using Kinds = std::array<Owned<VkPipeline>, static_cast<std::size_t>(PipelineKind::count)>;
  VkRenderPass pass = VK_NULL_HANDLE;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  bool depth_only = false;  ///< the shadow kinds only
  const char* tag = "";     ///< debug-name prefix
  Kinds pipelines;  ///< SKINNING = 0 (linear blend), built with the set
  /// SKINNING = 1 and 2 (PaletteLayout::dual_quaternions, _scaled), only for usesSkinnedVert() kinds;
  /// built by PipelineCache::prepare for the first frame that draws with that layout.
  std::array<Kinds, 2> dual_quaternion;
  std::array<bool, 2> dual_quaternion_built{};
  VkPipeline get(PipelineKind k, PaletteLayout layout = PaletteLayout::matrices) const {
    const auto i = static_cast<std::size_t>(k);
    if (layout == PaletteLayout::matrices || !usesSkinnedVert(k)) return pipelines[i].get();
    return dual_quaternion[layout == PaletteLayout::dual_quaternions ? 0 : 1][i].get();
  }
};

class PipelineCache {
 public:
  /// Layouts, shader modules, sampler and descriptor pool.
  /// `eager`: forPass also builds the dual-quaternion variants (else prepare does, on first use).
  Status create(Device& dev, bool eager = false);
  /// The pipelines for `pass` drawing `samples` per pixel (the key), built on the first call
  /// for it: the colour kinds for a colour + depth pass, the shadow kinds for a depth-only one.
  Result<const PipelineSet*> forPass(VkRenderPass pass, const char* tag, bool depth_only = false,
                                     VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT);
  /// Builds the dual-quaternion variants of `set` that `frame`'s draws need and that are not built yet
  /// (each layout's once; later frames cost one pass over the draws). On failure the set is unchanged.
  Status prepare(const PipelineSet& set, const FrameDesc& frame);
  /// Drops the pipelines built for `pass` (before the pass is destroyed).
  void release(VkRenderPass pass);

  VkDescriptorSetLayout frameSetLayout() const { return set0_layout_.get(); }    ///< set 0: palette, output, frame, draws, shadow map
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
  Result<Owned<VkPipeline>> build(PipelineKind kind, VkRenderPass pass, VkSampleCountFlagBits samples,
                                  std::int32_t skinning) const;
  /// Builds every kind of `set` (its pass's kinds) with skinned.vert's SKINNING = `skinning`.
  Status buildKinds(PipelineSet& set, std::int32_t skinning) const;

  Device* dev_ = nullptr;
  bool eager_ = false;  ///< forPass builds the dual-quaternion variants too
  Owned<VkDescriptorSetLayout> set0_layout_, set1_layout_, set2_layout_;
  Owned<VkPipelineLayout> layout_;
  Owned<VkDescriptorPool> pool_;
  Owned<VkSampler> sampler_;
  Owned<VkShaderModule> skinned_vs_, static_vs_, lit_fs_, line_vs_, line_fs_, ground_vs_, ground_fs_, shadow_cutout_fs_,
      background_vs_, background_fs_;
  std::vector<std::unique_ptr<PipelineSet>> sets_;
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
