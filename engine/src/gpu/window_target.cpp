// WindowTarget: surface swapchain, resize/minimize handling, present, screenshots.
#include "gpu/window_target.hpp"

#include <algorithm>
#include <string>

#define GLFW_INCLUDE_NONE
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_vulkan.h>

namespace ossa::gpu {

Status WindowTarget::create(Device& dev, PipelineCache& pipes, GLFWwindow* window, bool vsync,
                            VkSampleCountFlagBits samples) {
  dev_ = &dev;
  samples_ = samples;
  pipes_ = &pipes;
  window_ = window;
  vsync_ = vsync;
  return recreate();
}

VkExtent2D WindowTarget::chooseExtent(const VkSurfaceCapabilitiesKHR& caps) const {
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window_, &fw, &fh);
  VkExtent2D extent = caps.currentExtent;
  if (extent.width == 0xFFFFFFFFu) {
    extent.width = std::clamp(std::uint32_t(std::max(fw, 0)), caps.minImageExtent.width, caps.maxImageExtent.width);
    extent.height = std::clamp(std::uint32_t(std::max(fh, 0)), caps.minImageExtent.height, caps.maxImageExtent.height);
  }
  return extent;
}

Result<VkSurfaceFormatKHR> WindowTarget::chooseFormat() const {
  std::uint32_t n = 0;
  vkGetPhysicalDeviceSurfaceFormatsKHR(dev_->physical(), dev_->surface(), &n, nullptr);
  std::vector<VkSurfaceFormatKHR> formats(n);
  vkGetPhysicalDeviceSurfaceFormatsKHR(dev_->physical(), dev_->surface(), &n, formats.data());
  if (formats.empty()) return makeError(Errc::vulkan, "the window surface offers no formats");
  // An sRGB format: the shaders write linear colour and the attachment encodes it, as offscreen.
  VkSurfaceFormatKHR fmt = formats[0];
  for (const auto& f : formats)
    if ((f.format == VK_FORMAT_B8G8R8A8_SRGB || f.format == VK_FORMAT_R8G8B8A8_SRGB) &&
        f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR)
      return f;
  return fmt;
}

VkPresentModeKHR WindowTarget::chooseMode() const {
  if (vsync_) return VK_PRESENT_MODE_FIFO_KHR;
  std::uint32_t n = 0;
  vkGetPhysicalDeviceSurfacePresentModesKHR(dev_->physical(), dev_->surface(), &n, nullptr);
  std::vector<VkPresentModeKHR> modes(n);
  vkGetPhysicalDeviceSurfacePresentModesKHR(dev_->physical(), dev_->surface(), &n, modes.data());
  for (VkPresentModeKHR want : {VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR})
    if (std::find(modes.begin(), modes.end(), want) != modes.end()) return want;
  return VK_PRESENT_MODE_FIFO_KHR;
}

Status WindowTarget::ensurePass(VkFormat format) {
  if (pass_ && format == format_) return {};
  return replaceColorDepthPass(*dev_, *pipes_, format, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, samples_, "ossa.window_pass",
                               "ossa.window", pass_, pipelines_);
}

Status WindowTarget::recreate() {
  dev_->waitIdle();
  VkSurfaceCapabilitiesKHR caps;
  OSSA_VK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(dev_->physical(), dev_->surface(), &caps),
          "vkGetPhysicalDeviceSurfaceCapabilitiesKHR");
  const VkExtent2D extent = chooseExtent(caps);
  if (extent.width == 0 || extent.height == 0) {  // minimized: keep the old swapchain, draw nothing
    extent_ = {0, 0};
    return {};
  }
  auto fmt = chooseFormat();
  if (!fmt) return fmt.error();
  std::uint32_t count = std::max(caps.minImageCount + 1, 2u);
  if (caps.maxImageCount) count = std::min(count, caps.maxImageCount);
  VkSwapchainCreateInfoKHR ci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  ci.surface = dev_->surface();
  ci.minImageCount = count;
  ci.imageFormat = fmt->format;
  ci.imageColorSpace = fmt->colorSpace;
  ci.imageExtent = extent;
  ci.imageArrayLayers = 1;
  ci.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  ci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  ci.preTransform = caps.currentTransform;
  ci.compositeAlpha = (caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
                          ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                          : VK_COMPOSITE_ALPHA_INHERIT_BIT_KHR;
  ci.presentMode = chooseMode();
  ci.clipped = VK_TRUE;
  ci.oldSwapchain = swapchain_.get();
  if (FaultInjection::fire(dev_->faults.swapchains))
    return vkError(VK_ERROR_SURFACE_LOST_KHR, "vkCreateSwapchainKHR (injected failure)");
  VkSwapchainKHR sc;
  OSSA_VK(vkCreateSwapchainKHR(dev_->get(), &ci, nullptr, &sc), "vkCreateSwapchainKHR");
  framebuffers_.clear();
  views_.clear();
  swapchain_ = Owned<VkSwapchainKHR>(dev_->get(), sc);
  dev_->name(VK_OBJECT_TYPE_SWAPCHAIN_KHR, sc, "ossa.swapchain");
  OSSA_TRY(ensurePass(fmt->format));
  format_ = fmt->format;
  extent_ = extent;
  OSSA_TRY(createViews(fmt->format, extent));
  if (imgui_active && count != min_images_) ImGui_ImplVulkan_SetMinImageCount(count);
  min_images_ = count;
  return {};
}

Status WindowTarget::createViews(VkFormat format, VkExtent2D extent) {
  VkDevice d = dev_->get();
  std::uint32_t n = 0;
  vkGetSwapchainImagesKHR(d, swapchain_.get(), &n, nullptr);
  images_.resize(n);
  vkGetSwapchainImagesKHR(d, swapchain_.get(), &n, images_.data());
  auto attachments = createColorDepthImages(*dev_, extent, format, samples_, "ossa.window");
  if (!attachments) return attachments.error();
  attachments_ = std::move(*attachments);
  for (std::uint32_t i = 0; i < n; ++i) {
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = images_[i];
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vi.format = format;
    vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkImageView v;
    OSSA_VK(vkCreateImageView(d, &vi, nullptr, &v), "vkCreateImageView (swapchain)");
    views_.emplace_back(d, v);
    dev_->name(VK_OBJECT_TYPE_IMAGE, images_[i], "ossa.swapchain.image" + std::to_string(i));
    auto fb = attachments_.framebuffer(*dev_, pass_.get(), v, extent, "ossa.swapchain.framebuffer" + std::to_string(i));
    if (!fb) return fb.error();
    framebuffers_.push_back(std::move(*fb));
  }
  auto rb = createReadback(*dev_, extent, "ossa.window.readback");
  if (!rb) return rb.error();
  readback_ = std::move(*rb);
  has_frame_ = false;
  return {};
}

Result<bool> WindowTarget::acquire(FrameSlot& slot, TargetFrame& out) {
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window_, &fw, &fh);
  if (fw == 0 || fh == 0) return false;  // minimized
  if (!swapchain_ || extent_.width != std::uint32_t(fw) || extent_.height != std::uint32_t(fh)) OSSA_TRY(recreate());
  if (extent_.width == 0) return false;
  std::uint32_t image = 0;
  VkResult r = vkAcquireNextImageKHR(dev_->get(), swapchain_.get(), UINT64_MAX, slot.image_acquired.get(),
                                     VK_NULL_HANDLE, &image);
  if (r == VK_ERROR_OUT_OF_DATE_KHR) {
    OSSA_TRY(recreate());
    return false;
  }
  if (r != VK_SUCCESS && r != VK_SUBOPTIMAL_KHR) return vkError(r, "vkAcquireNextImageKHR");
  out.pass = pass_.get();
  out.framebuffer = framebuffers_[image].get();
  out.extent = extent_;
  out.pipelines = pipelines_;
  out.wait = slot.image_acquired.get();
  out.signal = slot.render_done.get();
  out.image = image;
  out.overlay = true;
  return true;
}

void WindowTarget::finish(VkCommandBuffer cmd, const TargetFrame& frame) {
  // Keep a copy of the frame for screenshots (the image is in PRESENT_SRC layout now).
  imageBarrier(cmd, images_[frame.image], colorLevels(),
               {VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
                VK_ACCESS_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT});
  recordReadback(cmd, images_[frame.image], frame.extent, readback_);
  imageBarrier(cmd, images_[frame.image], colorLevels(),
               {VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_ACCESS_TRANSFER_READ_BIT, 0,
                VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT});
}

Status WindowTarget::present(const TargetFrame& frame) {
  has_frame_ = true;
  VkSwapchainKHR sc = swapchain_.get();
  VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  pi.waitSemaphoreCount = 1;
  pi.pWaitSemaphores = &frame.signal;
  pi.swapchainCount = 1;
  pi.pSwapchains = &sc;
  pi.pImageIndices = &frame.image;
  const VkResult r = vkQueuePresentKHR(dev_->queue(), &pi);
  if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR) return recreate();
  if (r != VK_SUCCESS) return vkError(r, "vkQueuePresentKHR");
  return {};
}

Result<ImageRgba8> WindowTarget::lastFrame() const {
  if (!has_frame_) return makeError(Errc::not_found, "no window frame has been presented yet");
  dev_->waitIdle();
  ImageRgba8 img;
  copyReadback(readback_, extent_, img);
  if (format_ == VK_FORMAT_B8G8R8A8_UNORM || format_ == VK_FORMAT_B8G8R8A8_SRGB)
    for (std::size_t i = 0; i < img.pixels.size(); i += 4) std::swap(img.pixels[i], img.pixels[i + 2]);
  return img;
}

}  // namespace ossa::gpu
