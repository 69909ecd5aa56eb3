// The images, framebuffer and read-back that the offscreen and window targets share (render_target.hpp).
#include "gpu/render_target.hpp"

#include <cstring>

#include "gpu/render_pass.hpp"

namespace ossa::gpu {

Result<Owned<VkFramebuffer>> ColorDepthImages::framebuffer(const Device& dev, VkRenderPass pass, VkImageView color,
                                                           VkExtent2D extent, const std::string& debug_name) const {
  const bool msaa = msaa_color.view.get() != VK_NULL_HANDLE;
  const VkImageView views[3] = {msaa ? msaa_color.view.get() : color, depth.view.get(), color};
  return createFramebuffer(dev, pass, std::span(views, msaa ? 3 : 2), extent, debug_name);
}

Result<ColorDepthImages> createColorDepthImages(Device& dev, VkExtent2D extent, VkFormat color,
                                                VkSampleCountFlagBits samples, const std::string& prefix) {
  ColorDepthImages out;
  auto depth = createImage(dev, extent.width, extent.height, VK_FORMAT_D32_SFLOAT,
                           VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT, prefix + ".depth", 1,
                           samples);
  if (!depth) return depth.error();
  out.depth = std::move(*depth);
  if (samples != VK_SAMPLE_COUNT_1_BIT) {
    auto mc = createImage(dev, extent.width, extent.height, color,
                          VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSIENT_ATTACHMENT_BIT,
                          VK_IMAGE_ASPECT_COLOR_BIT, prefix + ".color_msaa", 1, samples);
    if (!mc) return mc.error();
    out.msaa_color = std::move(*mc);
  }
  return out;
}

Result<Buffer> createReadback(Device& dev, VkExtent2D extent, const std::string& debug_name) {
  return createBuffer(dev, VkDeviceSize(extent.width) * extent.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true,
                      debug_name);
}

void recordReadback(VkCommandBuffer cmd, VkImage image, VkExtent2D extent, const Buffer& readback) {
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {extent.width, extent.height, 1};
  vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.buffer.get(), 1, &region);
}

void copyReadback(const Buffer& readback, VkExtent2D extent, ImageRgba8& out) {
  out.width = int(extent.width);
  out.height = int(extent.height);
  out.pixels.resize(std::size_t(extent.width) * extent.height * 4);
  std::memcpy(out.pixels.data(), readback.mapped, out.pixels.size());
}

}  // namespace ossa::gpu
