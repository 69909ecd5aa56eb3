// Buffers and images with their memory; uploads through the staging ring.
#include "gpu/buffers.hpp"

#include <algorithm>
#include <cstring>
#include <vector>

#include "gpu/staging_ring.hpp"

namespace ossa::gpu {

Result<Buffer> createBuffer(Device& dev, VkDeviceSize size, VkBufferUsageFlags usage, bool host_visible,
                            const std::string& debug_name) {
  Buffer b;
  b.size = size;
  VkBufferCreateInfo ci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  ci.size = size;
  ci.usage = usage | (host_visible ? 0 : VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  ci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkBuffer buf;
  OSSA_VK(vkCreateBuffer(dev.get(), &ci, nullptr, &buf), "vkCreateBuffer for " + debug_name);
  ++dev.counters.buffer_creations;
  b.buffer = Owned<VkBuffer>(dev.get(), buf);
  dev.name(VK_OBJECT_TYPE_BUFFER, buf, debug_name);
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(dev.get(), buf, &req);
  VkMemoryPropertyFlags flags = host_visible
                                    ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT
                                    : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
  auto mem = dev.allocate(req, flags, true, debug_name);
  if (!mem) return mem.error();
  b.memory = std::move(*mem);
  OSSA_VK(vkBindBufferMemory(dev.get(), buf, b.memory.get(), b.memory.offset()), "vkBindBufferMemory");
  if (host_visible) b.mapped = b.memory.mapped();  // the pool maps host-visible blocks once
  return b;
}

Result<Image> createImage(Device& dev, std::uint32_t w, std::uint32_t h, VkFormat format, VkImageUsageFlags usage,
                          VkImageAspectFlags aspect, const std::string& debug_name, std::uint32_t mip_levels,
                          VkSampleCountFlagBits samples) {
  Image img;
  img.format = format;
  img.width = w;
  img.height = h;
  img.mip_levels = mip_levels;
  VkImageCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ci.imageType = VK_IMAGE_TYPE_2D;
  ci.format = format;
  ci.extent = {w, h, 1};
  ci.mipLevels = mip_levels;
  ci.arrayLayers = 1;
  ci.samples = samples;
  ci.tiling = VK_IMAGE_TILING_OPTIMAL;
  ci.usage = usage;
  ci.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImage image;
  OSSA_VK(vkCreateImage(dev.get(), &ci, nullptr, &image), "vkCreateImage for " + debug_name);
  img.image = Owned<VkImage>(dev.get(), image);
  dev.name(VK_OBJECT_TYPE_IMAGE, image, debug_name);
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(dev.get(), image, &req);
  auto mem = dev.allocate(req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, false, debug_name);
  if (!mem) return mem.error();
  img.memory = std::move(*mem);
  OSSA_VK(vkBindImageMemory(dev.get(), image, img.memory.get(), img.memory.offset()), "vkBindImageMemory");
  VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  vi.image = image;
  vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
  vi.format = format;
  vi.subresourceRange = {aspect, 0, mip_levels, 0, 1};
  VkImageView view;
  OSSA_VK(vkCreateImageView(dev.get(), &vi, nullptr, &view), "vkCreateImageView for " + debug_name);
  img.view = Owned<VkImageView>(dev.get(), view);
  dev.name(VK_OBJECT_TYPE_IMAGE_VIEW, view, debug_name + ".view");
  return img;
}

Status uploadToBuffer(Device& dev, Buffer& dst, const void* data, VkDeviceSize size) {
  auto staged = dev.uploads().stage(data, size);
  if (!staged) return staged.error();
  VkBufferCopy copy{staged->offset, 0, size};
  vkCmdCopyBuffer(staged->cmd, staged->buffer, dst.buffer.get(), 1, &copy);
  return {};
}

void imageBarrier(VkCommandBuffer cmd, VkImage image, const VkImageSubresourceRange& range, const LayoutChange& c) {
  VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = range;
  b.oldLayout = c.from;
  b.newLayout = c.to;
  b.srcAccessMask = c.src_access;
  b.dstAccessMask = c.dst_access;
  vkCmdPipelineBarrier(cmd, c.src_stage, c.dst_stage, 0, 0, nullptr, 0, nullptr, 1, &b);
}

namespace {

/// A layout transition of `levels` mip levels from `base` of a colour image.
void transition(VkCommandBuffer cmd, VkImage image, std::uint32_t base, std::uint32_t levels, VkImageLayout from,
                VkImageLayout to, VkAccessFlags src_access, VkAccessFlags dst_access, VkPipelineStageFlags src_stage,
                VkPipelineStageFlags dst_stage) {
  imageBarrier(cmd, image, colorLevels(base, levels), {from, to, src_access, dst_access, src_stage, dst_stage});
}

/// Level i from level i - 1 by a linear halving blit, for every level; leaves them all in TRANSFER_SRC.
void blitMipChain(VkCommandBuffer cmd, const Image& img) {
  auto w = std::int32_t(img.width), h = std::int32_t(img.height);
  for (std::uint32_t i = 1; i < img.mip_levels; ++i) {
    transition(cmd, img.image.get(), i - 1, 1, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
               VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
               VK_PIPELINE_STAGE_TRANSFER_BIT);
    const std::int32_t nw = std::max(w / 2, 1), nh = std::max(h / 2, 1);
    VkImageBlit blit{};
    blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, i - 1, 0, 1};
    blit.srcOffsets[1] = {w, h, 1};
    blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, i, 0, 1};
    blit.dstOffsets[1] = {nw, nh, 1};
    vkCmdBlitImage(cmd, img.image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, img.image.get(),
                   VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit, VK_FILTER_LINEAR);
    w = nw;
    h = nh;
  }
  const std::uint32_t last = img.mip_levels - 1;
  transition(cmd, img.image.get(), last, 1, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
             VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
             VK_PIPELINE_STAGE_TRANSFER_BIT);
}

}  // namespace

std::uint32_t mipLevelsFor(const Device& dev, VkFormat format, std::uint32_t w, std::uint32_t h) {
  VkFormatProperties fp;
  vkGetPhysicalDeviceFormatProperties(dev.physical(), format, &fp);
  constexpr VkFormatFeatureFlags need = VK_FORMAT_FEATURE_BLIT_SRC_BIT | VK_FORMAT_FEATURE_BLIT_DST_BIT |
                                        VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
  if ((fp.optimalTilingFeatures & need) != need) return 1;  // no blits: level 0 only
  std::uint32_t levels = 1;
  for (std::uint32_t s = std::max(w, h); s > 1; s /= 2) ++levels;
  return levels;
}

Status uploadToImage(Device& dev, Image& dst, const void* rgba, VkDeviceSize size) {
  auto staged = dev.uploads().stage(rgba, size);
  if (!staged) return staged.error();
  VkCommandBuffer cmd = staged->cmd;
  VkImage image = dst.image.get();
  transition(cmd, image, 0, dst.mip_levels, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0,
             VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
  VkBufferImageCopy region{};
  region.bufferOffset = staged->offset;
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {dst.width, dst.height, 1};
  vkCmdCopyBufferToImage(cmd, staged->buffer, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
  VkImageLayout from = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
  VkAccessFlags access = VK_ACCESS_TRANSFER_WRITE_BIT;
  if (dst.mip_levels > 1) {
    blitMipChain(cmd, dst);
    from = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    access = VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  }
  transition(cmd, image, 0, dst.mip_levels, from, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, access,
             VK_ACCESS_SHADER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT);
  return {};
}

Status uploadLevels(Device& dev, Image& dst, std::span<const std::span<const std::byte>> levels) {
  // One staged range for every level, so that their copies land in one batch.
  std::vector<std::byte> bytes;
  for (const auto& l : levels) bytes.insert(bytes.end(), l.begin(), l.end());
  auto staged = dev.uploads().stage(bytes.data(), std::max<VkDeviceSize>(bytes.size(), 4));
  if (!staged) return staged.error();
  std::vector<VkBufferImageCopy> regions(levels.size());
  VkDeviceSize offset = staged->offset;
  for (std::uint32_t i = 0; i < levels.size(); ++i) {
    regions[i].bufferOffset = offset;
    regions[i].imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, i, 0, 1};
    regions[i].imageExtent = {std::max(dst.width >> i, 1u), std::max(dst.height >> i, 1u), 1};
    offset += levels[i].size();
  }
  VkCommandBuffer cmd = staged->cmd;
  VkImage image = dst.image.get();
  transition(cmd, image, 0, dst.mip_levels, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0,
             VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
  vkCmdCopyBufferToImage(cmd, staged->buffer, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                         static_cast<std::uint32_t>(regions.size()), regions.data());
  transition(cmd, image, 0, dst.mip_levels, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
             VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_SHADER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
             VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT);
  return {};
}

}  // namespace ossa::gpu
