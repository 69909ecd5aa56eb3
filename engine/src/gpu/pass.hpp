#pragma once
// A pass: one step of the frame. It declares where it draws (its attachments)
// and which frame data it reads, and records its commands. The frame recorder
// runs the same ordered list of passes (pass_list.cpp) into any render target.
// docs/rendering.md shows how to add one.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "gpu/frame_slots.hpp"
#include "gpu/pipeline_cache.hpp"
#include "gpu/resource_tables.hpp"
#include "ossa/gpu/gpu_types.hpp"

namespace ossa::gpu {

/// Where a pass draws.
enum class PassAttachments : std::uint8_t {
  target,  ///< the target's colour + depth, inside the frame's render pass (begun once for all such passes)
  own,     ///< attachments the pass owns (a shadow map); it begins and ends its own render pass, before the target's
};

/// Frame data a pass reads (or, for `writes`, produces for later passes): bit flags.
enum PassInput : std::uint32_t {
  kInputDraws = 1u << 0,      ///< FrameDesc::draws with the DrawData table and the meshes/textures they name
  kInputPalettes = 1u << 1,   ///< the joint palette storage buffer
  kInputLines = 1u << 2,      ///< FrameDesc::lines in the slot's line vertex buffer
  kInputOverlay = 1u << 3,    ///< the Dear ImGui draw data of the frame
  kInputWriteBack = 1u << 4,  ///< the write-back output buffer (skinOnGpu)
  kInputShadowMap = 1u << 5,  ///< the key light's shadow map (set 0, binding 4)
};

/// What a pass declares about itself.
struct PassInfo {
  const char* name = "";                                  ///< for debug labels and errors
  PassAttachments attachments = PassAttachments::target;  ///< where it draws
  std::uint32_t reads = 0;                                ///< PassInput bits
  std::uint32_t writes = 0;                               ///< PassInput bits made for later passes
};

/// Everything a pass may use while recording one frame. Valid during record() only.
struct PassContext {
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  const FrameDesc* frame = nullptr;
  const FrameSlot* slot = nullptr;       ///< the frame's buffers and set 0
  const PipelineSet* pipelines = nullptr;  ///< built for the target's render pass
  const PipelineCache* cache = nullptr;  ///< the shared pipeline layout
  const MeshTable* meshes = nullptr;
  const TextureTable* textures = nullptr;
  const ShadowMap* shadow = nullptr;     ///< the key light's shadow map (its pass, framebuffer, pipelines)
  VkExtent2D extent{0, 0};
  bool overlay = false;                  ///< the ImGui overlay is to be drawn into this target
};

class Pass {
 public:
  virtual ~Pass() = default;
  virtual PassInfo info() const = 0;
  /// Builds the pipelines record() will look up for this frame (PipelineCache::require), before
  /// anything is recorded: recording then only finds them.
  virtual Status prepare(const PassContext& ctx, PipelineCache& cache) const {
    (void)ctx;
    (void)cache;
    return {};
  }
  /// Records the pass's commands (inside the target's render pass for PassAttachments::target).
  virtual void record(const PassContext& ctx) const = 0;
};

/// Records draw `index` of the frame with the bound pipeline: its index as the push
/// constant (the shaders read the rest from the draw table), its mesh's vertex and
/// index buffers, and one instanced indexed draw. Shared by every pass that draws meshes.
/// `depth_only` (the shadow pass) draws the draw's DrawItem::shadow_lod instead of its lod.
void recordDraw(const PassContext& ctx, std::uint32_t index, bool depth_only = false);

/// The pipeline key a pass draws `d` with; false leaves the draw out.
using PickKey = bool (*)(const FrameDesc& frame, const DrawItem& d, PipelineKey& key);

/// Builds the pipelines of `set` that `pick` gives the frame's draws (a mesh pass's prepare()).
Status prepareMeshDraws(const PassContext& ctx, PipelineCache& cache, const PipelineSet& set, PickKey pick);
/// Records every draw of the frame that `pick` gives a key, in FrameDesc::draws order, with
/// the key's pipeline of `set`: binds the pipeline when it changes, the draw's texture sets
/// (sets 1 and 3), then recordDraw. Shared by the scene, blend and shadow passes
/// (`depth_only`: the shadow pass, see recordDraw).
void recordMeshDraws(const PassContext& ctx, const PipelineSet& set, PickKey pick, bool depth_only = false);

/// An ordered list of passes, recorded front to back.
using PassList = std::span<const std::unique_ptr<Pass>>;

/// The frame's passes, in order (pass_list.cpp: one entry per pass).
std::vector<std::unique_ptr<Pass>> makeFramePasses();
/// The passes of a GPU skinning read-back (skinOnGpu): the write-back pass alone.
std::vector<std::unique_ptr<Pass>> makeWriteBackPasses();
/// Checks that every input a pass reads that some pass writes is written by an earlier pass.
Status checkPassOrder(PassList passes);

}  // namespace ossa::gpu
