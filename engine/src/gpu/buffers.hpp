#pragma once
// Buffers and images with their memory, created from a Device; uploads.
// Each owns its Vulkan objects (RAII): dropping one gives its memory back to the pool.
#include <cstdint>
#include <cstddef>
#include <span>
#include <string>

#include "gpu/device.hpp"

namespace ossa::gpu {

struct Buffer {
  Owned<VkBuffer> buffer;
  Memory memory;
  VkDeviceSize size = 0;
  void* mapped = nullptr;  ///< persistent mapping for host-visible buffers (the pool block's)
};

struct Image {
  Owned<VkImage> image;
  Memory memory;
  Owned<VkImageView> view;
  VkFormat format = VK_FORMAT_UNDEFINED;
  std::uint32_t width = 0, height = 0;
  std::uint32_t mip_levels = 1;
};

/// A buffer of `size` bytes; host-visible ones are coherent and persistently mapped,
/// the others device-local (and transfer destinations).
Result<Buffer> createBuffer(Device& dev, VkDeviceSize size, VkBufferUsageFlags usage, bool host_visible,
                            const std::string& debug_name);
/// A 2D device-local image with `mip_levels` levels, `samples` per pixel and a view of `aspect` over every level.
Result<Image> createImage(Device& dev, std::uint32_t w, std::uint32_t h, VkFormat format, VkImageUsageFlags usage,
                          VkImageAspectFlags aspect, const std::string& debug_name, std::uint32_t mip_levels = 1,
                          VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT);
/// Copies `size` bytes into a device-local buffer through the staging ring (StagingRing):
/// the copy runs in the open upload batch, before the next frame.
Status uploadToBuffer(Device& dev, Buffer& dst, const void* data, VkDeviceSize size);
/// Copies RGBA8 pixels into level 0 of `dst`, fills its other levels by halving blits
/// (the format must support linear blits when it has more than one; see mipLevelsFor),
/// and leaves it in SHADER_READ_ONLY_OPTIMAL, in the open upload batch as uploadToBuffer.
Status uploadToImage(Device& dev, Image& dst, const void* rgba, VkDeviceSize size);
/// Copies every level of `dst` from `levels` (level i from levels[i], tightly packed texels of
/// dst's format; there must be dst.mip_levels of them) and leaves it in SHADER_READ_ONLY_OPTIMAL
/// (waits for the queue). For images whose levels are computed, not blitted (the environment).
Status uploadLevels(Device& dev, Image& dst, std::span<const std::span<const std::byte>> levels);
/// Levels of a full mip chain of a w x h image of `format` (1 + floor(log2(max(w, h)))),
/// or 1 when the device cannot blit the format with linear filtering.
/// One image layout transition: a vkCmdPipelineBarrier with one VkImageMemoryBarrier over `range`,
/// from `from` to `to`, the access and stage masks on either side, no queue-family transfer.
struct LayoutChange {
  VkImageLayout from = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImageLayout to = VK_IMAGE_LAYOUT_UNDEFINED;
  VkAccessFlags src_access = 0, dst_access = 0;
  VkPipelineStageFlags src_stage = VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT;
  VkPipelineStageFlags dst_stage = VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT;
};
void imageBarrier(VkCommandBuffer cmd, VkImage image, const VkImageSubresourceRange& range, const LayoutChange& c);
/// The colour aspect's mip levels [base, base + levels) of layer 0.
inline VkImageSubresourceRange colorLevels(std::uint32_t base = 0, std::uint32_t levels = 1) {
  return {VK_IMAGE_ASPECT_COLOR_BIT, base, levels, 0, 1};
}

std::uint32_t mipLevelsFor(const Device& dev, VkFormat format, std::uint32_t w, std::uint32_t h);

}  // namespace ossa::gpu
