#pragma once
// A render target: what a frame is drawn into. The frame recorder asks it for
// this frame's image (acquire), records the passes into its render pass, lets
// it record what follows (read-back copies), submits, and lets it present.
// Two kinds: OffscreenTarget (an image read back to the CPU) and WindowTarget
// (a surface's swapchain).
#include "gpu/frame_slots.hpp"
#include "gpu/pipeline_cache.hpp"

namespace ossa::gpu {

/// This frame's image of a target.
struct TargetFrame {
  VkRenderPass pass = VK_NULL_HANDLE;
  VkFramebuffer framebuffer = VK_NULL_HANDLE;
  VkExtent2D extent{0, 0};
  const PipelineSet* pipelines = nullptr;  ///< built for `pass`
  VkSemaphore wait = VK_NULL_HANDLE;       ///< the submit waits for it (window: image acquired)
  VkSemaphore signal = VK_NULL_HANDLE;     ///< the submit signals it (window: ready to present)
  std::uint32_t image = 0;                 ///< swapchain image index
  bool overlay = false;                    ///< this target can draw the ImGui overlay
};

/// The highest sample count of `dev`'s colour + depth framebuffers that is not above
/// `requested` (at least 1, at most 8): what `--msaa N` and GpuOptions::msaa get.
inline VkSampleCountFlagBits supportedSamples(const Device& dev, int requested) {
  const VkSampleCountFlags ok = dev.properties().limits.framebufferColorSampleCounts &
                                dev.properties().limits.framebufferDepthSampleCounts;
  for (int s = 8; s > 1; s /= 2)
    if (s <= requested && (ok & VkSampleCountFlags(s))) return static_cast<VkSampleCountFlagBits>(s);
  return VK_SAMPLE_COUNT_1_BIT;
}

class RenderTarget {
 public:
  virtual ~RenderTarget() = default;
  /// This frame's image into `out`. Returns false when there is nothing to draw
  /// now (a minimized window, a swapchain just recreated).
  virtual Result<bool> acquire(FrameSlot& slot, TargetFrame& out) = 0;
  /// Records what follows the render pass (read-back copies, barriers to the host).
  virtual void finish(VkCommandBuffer cmd, const TargetFrame& frame) = 0;
  /// After the submit: presents the image (window) or does nothing.
  virtual Status present(const TargetFrame& frame) = 0;
};

}  // namespace ossa::gpu
