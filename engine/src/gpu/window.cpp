// Window presentation: surface swapchain, resize/minimize handling, Dear ImGui backend.
#include <algorithm>
#include <cstring>

#include "gpu/gpu_impl.hpp"
#include "ossa/core/log.hpp"

#define GLFW_INCLUDE_NONE
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_vulkan.h>

namespace ossa::gpu {

Status Gpu::Impl::createSwapchain() {
  VkDevice d = dev.device;
  vkDeviceWaitIdle(d);
  VkSurfaceCapabilitiesKHR caps;
  OSSA_VK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(physical, inst.surface, &caps),
          "vkGetPhysicalDeviceSurfaceCapabilitiesKHR");
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(options.window, &fw, &fh);
  VkExtent2D extent = caps.currentExtent;
  if (extent.width == 0xFFFFFFFFu) {
    extent.width = std::clamp(std::uint32_t(std::max(fw, 0)), caps.minImageExtent.width, caps.maxImageExtent.width);
    extent.height = std::clamp(std::uint32_t(std::max(fh, 0)), caps.minImageExtent.height, caps.maxImageExtent.height);
  }
  if (extent.width == 0 || extent.height == 0) {  // minimized: keep the old swapchain, draw nothing
    swap.extent = {0, 0};
    return {};
  }
  std::uint32_t n = 0;
  vkGetPhysicalDeviceSurfaceFormatsKHR(physical, inst.surface, &n, nullptr);
  std::vector<VkSurfaceFormatKHR> formats(n);
  vkGetPhysicalDeviceSurfaceFormatsKHR(physical, inst.surface, &n, formats.data());
  if (formats.empty()) return makeError(Errc::vulkan, "the window surface offers no formats");
  VkSurfaceFormatKHR fmt = formats[0];
  for (const auto& f : formats)
    if ((f.format == VK_FORMAT_B8G8R8A8_UNORM || f.format == VK_FORMAT_R8G8B8A8_UNORM) &&
        f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR)
      fmt = f;
  vkGetPhysicalDeviceSurfacePresentModesKHR(physical, inst.surface, &n, nullptr);
  std::vector<VkPresentModeKHR> modes(n);
  vkGetPhysicalDeviceSurfacePresentModesKHR(physical, inst.surface, &n, modes.data());
  VkPresentModeKHR mode = VK_PRESENT_MODE_FIFO_KHR;
  if (!options.vsync) {
    for (VkPresentModeKHR want : {VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR})
      if (std::find(modes.begin(), modes.end(), want) != modes.end()) {
        mode = want;
        break;
      }
  }
  std::uint32_t count = std::max(caps.minImageCount + 1, 2u);
  if (caps.maxImageCount) count = std::min(count, caps.maxImageCount);

  VkSwapchainCreateInfoKHR ci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  ci.surface = inst.surface;
  ci.minImageCount = count;
  ci.imageFormat = fmt.format;
  ci.imageColorSpace = fmt.colorSpace;
  ci.imageExtent = extent;
  ci.imageArrayLayers = 1;
  ci.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  ci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  ci.preTransform = caps.currentTransform;
  ci.compositeAlpha = (caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
                          ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                          : VK_COMPOSITE_ALPHA_INHERIT_BIT_KHR;
  ci.presentMode = mode;
  ci.clipped = VK_TRUE;
  ci.oldSwapchain = swap.swapchain.get();
  VkSwapchainKHR sc;
  if (injected(swapchains_before_failure))
    return vkError(VK_ERROR_SURFACE_LOST_KHR, "vkCreateSwapchainKHR (injected failure)");
  OSSA_VK(vkCreateSwapchainKHR(d, &ci, nullptr, &sc), "vkCreateSwapchainKHR");
  Swapchain s;
  s.swapchain = Owned<VkSwapchainKHR>(d, sc);
  name(VK_OBJECT_TYPE_SWAPCHAIN_KHR, sc, "ossa.swapchain");
  s.format = fmt.format;
  s.extent = extent;
  vkGetSwapchainImagesKHR(d, sc, &n, nullptr);
  s.images.resize(n);
  vkGetSwapchainImagesKHR(d, sc, &n, s.images.data());

  if (!window_pass || swap.format != fmt.format) {
    auto pass = createRenderPass(fmt.format, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, "ossa.window_pass");
    if (!pass) return pass.error();
    window_pipes = {};
    window_pass = std::move(*pass);
    OSSA_TRY(createPipelines(window_pipes, window_pass.get(), "ossa.window"));
  }
  auto depth = createImage(extent.width, extent.height, VK_FORMAT_D32_SFLOAT,
                           VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT,
                           "ossa.window.depth");
  if (!depth) return depth.error();
  s.depth = std::move(*depth);
  for (std::uint32_t i = 0; i < n; ++i) {
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = s.images[i];
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vi.format = fmt.format;
    vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkImageView v;
    OSSA_VK(vkCreateImageView(d, &vi, nullptr, &v), "vkCreateImageView (swapchain)");
    s.views.emplace_back(d, v);
    name(VK_OBJECT_TYPE_IMAGE, s.images[i], "ossa.swapchain.image" + std::to_string(i));
    VkImageView atts[2] = {v, s.depth.view.get()};
    VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fi.renderPass = window_pass.get();
    fi.attachmentCount = 2;
    fi.pAttachments = atts;
    fi.width = extent.width;
    fi.height = extent.height;
    fi.layers = 1;
    VkFramebuffer fb;
    OSSA_VK(vkCreateFramebuffer(d, &fi, nullptr, &fb), "vkCreateFramebuffer (swapchain)");
    s.framebuffers.emplace_back(d, fb);
  }
  auto rb = createBuffer(VkDeviceSize(extent.width) * extent.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true,
                         "ossa.window.readback");
  if (!rb) return rb.error();
  s.readback = std::move(*rb);
  swap = std::move(s);
  if (imgui) ImGui_ImplVulkan_SetMinImageCount(count);
  return {};
}

Status Gpu::renderToWindow(const FrameDesc& frame, bool draw_imgui) {
  Impl& m = *impl_;
  if (!m.inst.surface) return makeError(Errc::invalid_argument, "renderToWindow without GpuOptions::window");
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(m.options.window, &fw, &fh);
  if (fw == 0 || fh == 0) return {};  // minimized
  if (!m.swap.swapchain || m.swap.extent.width != std::uint32_t(fw) || m.swap.extent.height != std::uint32_t(fh))
    OSSA_TRY(m.createSwapchain());
  if (m.swap.extent.width == 0) return {};

  FrameSlot& slot = m.frames[m.frame_index];
  OSSA_TRY(m.waitSlot(slot));
  std::uint32_t image = 0;
  VkResult r = vkAcquireNextImageKHR(m.dev.device, m.swap.swapchain.get(), UINT64_MAX, slot.image_acquired.get(),
                                     VK_NULL_HANDLE, &image);
  if (r == VK_ERROR_OUT_OF_DATE_KHR) return m.createSwapchain();
  if (r != VK_SUCCESS && r != VK_SUBOPTIMAL_KHR) return vkError(r, "vkAcquireNextImageKHR");
  m.frame_index = (m.frame_index + 1) % kFramesInFlight;
  OSSA_TRY(m.uploadFrameData(slot, frame));

  VkCommandBuffer cmd = slot.cmd;
  OSSA_TRY(m.beginScenePass(cmd, m.window_pass.get(), m.swap.framebuffers[image].get(), m.swap.extent,
                            frame.clear_color));
  OSSA_TRY(m.recordScene(cmd, slot, m.window_pipes, frame, m.swap.extent));
  if (draw_imgui && m.imgui)
    if (ImDrawData* dd = ImGui::GetDrawData()) ImGui_ImplVulkan_RenderDrawData(dd, cmd);
  vkCmdEndRenderPass(cmd);
  // Keep a copy of the frame for screenshots (the image is in PRESENT_SRC layout now).
  VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = m.swap.images[image];
  b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  b.oldLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
  b.newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  b.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  b.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0,
                       nullptr, 0, nullptr, 1, &b);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {m.swap.extent.width, m.swap.extent.height, 1};
  vkCmdCopyImageToBuffer(cmd, m.swap.images[image], VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                         m.swap.readback.buffer.get(), 1, &region);
  b.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  b.newLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
  b.srcAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  b.dstAccessMask = 0;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 0, 0, nullptr, 0,
                       nullptr, 1, &b);
  OSSA_VK(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");

  VkFence f = slot.fence.get();
  OSSA_VK(vkResetFences(m.dev.device, 1, &f), "vkResetFences");
  VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  VkSemaphore acquired = slot.image_acquired.get(), done = slot.render_done.get();
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.waitSemaphoreCount = 1;
  si.pWaitSemaphores = &acquired;
  si.pWaitDstStageMask = &wait_stage;
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cmd;
  si.signalSemaphoreCount = 1;
  si.pSignalSemaphores = &done;
  if (Impl::injected(m.submits_before_device_lost))
    return vkError(VK_ERROR_DEVICE_LOST, "vkQueueSubmit (injected failure)");
  OSSA_VK(vkQueueSubmit(m.queue, 1, &si, f), "vkQueueSubmit");
  slot.submitted = true;
  m.swap.has_frame = true;

  VkSwapchainKHR sc = m.swap.swapchain.get();
  VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  pi.waitSemaphoreCount = 1;
  pi.pWaitSemaphores = &done;
  pi.swapchainCount = 1;
  pi.pSwapchains = &sc;
  pi.pImageIndices = &image;
  r = vkQueuePresentKHR(m.queue, &pi);
  if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR) return m.createSwapchain();
  if (r != VK_SUCCESS) return vkError(r, "vkQueuePresentKHR");
  return {};
}

Result<ImageRgba8> Gpu::lastWindowFrame() {
  Impl& m = *impl_;
  if (!m.swap.has_frame) return makeError(Errc::not_found, "no window frame has been presented yet");
  vkDeviceWaitIdle(m.dev.device);
  ImageRgba8 img;
  img.width = int(m.swap.extent.width);
  img.height = int(m.swap.extent.height);
  img.pixels.resize(std::size_t(img.width) * img.height * 4);
  std::memcpy(img.pixels.data(), m.swap.readback.mapped, img.pixels.size());
  if (m.swap.format == VK_FORMAT_B8G8R8A8_UNORM || m.swap.format == VK_FORMAT_B8G8R8A8_SRGB)
    for (std::size_t i = 0; i < img.pixels.size(); i += 4) std::swap(img.pixels[i], img.pixels[i + 2]);
  return img;
}

namespace {
void checkImGuiVk(VkResult r) {
  if (r != VK_SUCCESS) log::error("imgui vulkan backend: " + vkResultName(r));
}
}  // namespace

Status Gpu::initImGui() {
  Impl& m = *impl_;
  if (!m.window_pass) return makeError(Errc::invalid_argument, "initImGui needs a window");
  VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 16};
  VkDescriptorPoolCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  ci.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
  ci.maxSets = 16;
  ci.poolSizeCount = 1;
  ci.pPoolSizes = &size;
  VkDescriptorPool pool;
  OSSA_VK(vkCreateDescriptorPool(m.dev.device, &ci, nullptr, &pool), "vkCreateDescriptorPool (imgui)");
  m.imgui_pool = Owned<VkDescriptorPool>(m.dev.device, pool);
  ImGui_ImplVulkan_InitInfo info{};
  info.Instance = m.inst.instance;
  info.PhysicalDevice = m.physical;
  info.Device = m.dev.device;
  info.QueueFamily = m.queue_family;
  info.Queue = m.queue;
  info.DescriptorPool = pool;
  info.MinImageCount = 2;
  info.ImageCount = static_cast<std::uint32_t>(std::max<std::size_t>(m.swap.images.size(), 2));
  info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
  info.CheckVkResultFn = checkImGuiVk;
  if (!ImGui_ImplVulkan_Init(&info, m.window_pass.get()))
    return makeError(Errc::vulkan, "ImGui_ImplVulkan_Init failed");
  m.imgui = true;
  auto cmd = m.beginOneShot();
  if (!cmd) return cmd.error();
  ImGui_ImplVulkan_CreateFontsTexture(*cmd);
  OSSA_TRY(m.endOneShot(*cmd));
  ImGui_ImplVulkan_DestroyFontUploadObjects();
  return {};
}

void Gpu::imguiNewFrame() {
  if (impl_->imgui) ImGui_ImplVulkan_NewFrame();
}

void Gpu::shutdownImGui() {
  Impl& m = *impl_;
  if (!m.imgui) return;
  vkDeviceWaitIdle(m.dev.device);
  ImGui_ImplVulkan_Shutdown();
  m.imgui = false;
  m.imgui_pool.reset();
}

}  // namespace ossa::gpu
