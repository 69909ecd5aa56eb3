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

/// What a colour + depth target draws into besides its single-sampled colour image
/// (the offscreen image, or a swapchain image): the multisampled colour when it draws
/// more than one sample per pixel, and the depth image, both at the target's samples.
struct ColorDepthImages {
  Image msaa_color;  ///< empty at one sample per pixel
  Image depth;
  /// A framebuffer in createColorDepthPass's attachment order, resolving into `color`:
  /// (msaa colour, depth, colour), or (colour, depth) at one sample.
  Result<Owned<VkFramebuffer>> framebuffer(const Device& dev, VkRenderPass pass, VkImageView color, VkExtent2D extent,
                                           const std::string& debug_name) const;
};
/// The images of ColorDepthImages for a target of `extent`, `color` format and `samples`,
/// named `<prefix>.depth` and `<prefix>.color_msaa`.
Result<ColorDepthImages> createColorDepthImages(Device& dev, VkExtent2D extent, VkFormat color,
                                                VkSampleCountFlagBits samples, const std::string& prefix);

/// A host-visible buffer that holds one RGBA8 image of `extent`.
Result<Buffer> createReadback(Device& dev, VkExtent2D extent, const std::string& debug_name);
/// Records the copy of `image` (in TRANSFER_SRC_OPTIMAL layout, colour, level 0) into `readback`.
void recordReadback(VkCommandBuffer cmd, VkImage image, VkExtent2D extent, const Buffer& readback);
/// The bytes a recorded read-back left in `readback`, as an RGBA8 image of `extent` (after the frame's fence).
void copyReadback(const Buffer& readback, VkExtent2D extent, ImageRgba8& out);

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
