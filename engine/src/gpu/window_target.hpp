#pragma once
// WindowTarget: a window's surface swapchain — its images, views and
// framebuffers, a depth image, the render pass in the surface's format — and
// a copy of the last presented frame for screenshots. Recreated when the
// window's size changes; a minimized window draws nothing.
#include <vector>

#include "gpu/render_target.hpp"

struct GLFWwindow;

namespace ossa::gpu {

class WindowTarget final : public RenderTarget {
 public:
  Status create(Device& dev, PipelineCache& pipes, GLFWwindow* window, bool vsync, VkSampleCountFlagBits samples);
  VkSampleCountFlagBits samples() const { return samples_; }
  VkRenderPass renderPass() const { return pass_.get(); }
  std::uint32_t imageCount() const { return static_cast<std::uint32_t>(images_.size()); }
  /// The last presented frame, RGBA8 (waits for the device).
  Result<ImageRgba8> lastFrame() const;
  /// Set while the ImGui backend is initialized (its image count follows the swapchain).
  bool imgui_active = false;

  Result<bool> acquire(FrameSlot& slot, TargetFrame& out) override;
  void finish(VkCommandBuffer cmd, const TargetFrame& frame) override;
  Status present(const TargetFrame& frame) override;

 private:
  /// Creates (or re-creates) the swapchain for the window's current size.
  Status recreate();
  Status createViews(VkFormat format, VkExtent2D extent);
  VkExtent2D chooseExtent(const VkSurfaceCapabilitiesKHR& caps) const;
  Result<VkSurfaceFormatKHR> chooseFormat() const;
  VkPresentModeKHR chooseMode() const;
  Status ensurePass(VkFormat format);

  Device* dev_ = nullptr;
  PipelineCache* pipes_ = nullptr;
  GLFWwindow* window_ = nullptr;
  bool vsync_ = true;
  VkSampleCountFlagBits samples_ = VK_SAMPLE_COUNT_1_BIT;
  Owned<VkRenderPass> pass_;
  const PipelineSet* pipelines_ = nullptr;
  Owned<VkSwapchainKHR> swapchain_;
  VkFormat format_ = VK_FORMAT_UNDEFINED;
  VkExtent2D extent_{0, 0};
  std::vector<VkImage> images_;
  std::vector<Owned<VkImageView>> views_;
  std::vector<Owned<VkFramebuffer>> framebuffers_;
  ColorDepthImages attachments_;  ///< depth, and the multisampled colour resolved into the swapchain image
  Buffer readback_;
  bool has_frame_ = false;
  std::uint32_t min_images_ = 2;
};

}  // namespace ossa::gpu
