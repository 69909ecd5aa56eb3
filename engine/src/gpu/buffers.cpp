// Device memory, buffers, images, staging uploads, one-shot command buffers.
#include <cstring>

#include "gpu/gpu_impl.hpp"

namespace ossa::gpu {

Result<std::uint32_t> Gpu::Impl::memoryType(std::uint32_t bits, VkMemoryPropertyFlags flags) const {
  for (std::uint32_t i = 0; i < mem_props.memoryTypeCount; ++i)
    if ((bits & (1u << i)) && (mem_props.memoryTypes[i].propertyFlags & flags) == flags) return i;
  return makeError(Errc::vulkan, "no Vulkan memory type with the required properties");
}

Status Gpu::Impl::allocate(VkMemoryRequirements req, VkMemoryPropertyFlags flags, Owned<VkDeviceMemory>& out,
                           const std::string& debug_name) {
  auto type = memoryType(req.memoryTypeBits, flags);
  if (!type) return type.error();
  if (allocations_before_failure == 0)
    return vkError(VK_ERROR_OUT_OF_DEVICE_MEMORY, "vkAllocateMemory for " + debug_name + " (injected failure)");
  if (allocations_before_failure > 0) --allocations_before_failure;
  ++counters.device_allocations;
  VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  ai.allocationSize = req.size;
  ai.memoryTypeIndex = *type;
  VkDeviceMemory mem;
  OSSA_VK(vkAllocateMemory(dev.device, &ai, nullptr, &mem), "vkAllocateMemory for " + debug_name);
  out = Owned<VkDeviceMemory>(dev.device, mem);
  name(VK_OBJECT_TYPE_DEVICE_MEMORY, mem, debug_name + ".memory");
  return {};
}

Result<Buffer> Gpu::Impl::createBuffer(VkDeviceSize size, VkBufferUsageFlags usage, bool host_visible,
                                       const std::string& debug_name) {
  Buffer b;
  b.size = size;
  VkBufferCreateInfo ci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  ci.size = size;
  ci.usage = usage | (host_visible ? 0 : VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  ci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkBuffer buf;
  OSSA_VK(vkCreateBuffer(dev.device, &ci, nullptr, &buf), "vkCreateBuffer for " + debug_name);
  ++counters.buffer_creations;
  b.buffer = Owned<VkBuffer>(dev.device, buf);
  name(VK_OBJECT_TYPE_BUFFER, buf, debug_name);
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(dev.device, buf, &req);
  VkMemoryPropertyFlags flags = host_visible
                                    ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT
                                    : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
  OSSA_TRY(allocate(req, flags, b.memory, debug_name));
  OSSA_VK(vkBindBufferMemory(dev.device, buf, b.memory.get(), 0), "vkBindBufferMemory");
  if (host_visible) OSSA_VK(vkMapMemory(dev.device, b.memory.get(), 0, VK_WHOLE_SIZE, 0, &b.mapped), "vkMapMemory");
  return b;
}

Result<Image> Gpu::Impl::createImage(std::uint32_t w, std::uint32_t h, VkFormat format, VkImageUsageFlags usage,
                                     VkImageAspectFlags aspect, const std::string& debug_name) {
  Image img;
  img.format = format;
  img.width = w;
  img.height = h;
  VkImageCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ci.imageType = VK_IMAGE_TYPE_2D;
  ci.format = format;
  ci.extent = {w, h, 1};
  ci.mipLevels = 1;
  ci.arrayLayers = 1;
  ci.samples = VK_SAMPLE_COUNT_1_BIT;
  ci.tiling = VK_IMAGE_TILING_OPTIMAL;
  ci.usage = usage;
  ci.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImage image;
  OSSA_VK(vkCreateImage(dev.device, &ci, nullptr, &image), "vkCreateImage for " + debug_name);
  img.image = Owned<VkImage>(dev.device, image);
  name(VK_OBJECT_TYPE_IMAGE, image, debug_name);
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(dev.device, image, &req);
  OSSA_TRY(allocate(req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, img.memory, debug_name));
  OSSA_VK(vkBindImageMemory(dev.device, image, img.memory.get(), 0), "vkBindImageMemory");
  VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  vi.image = image;
  vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
  vi.format = format;
  vi.subresourceRange = {aspect, 0, 1, 0, 1};
  VkImageView view;
  OSSA_VK(vkCreateImageView(dev.device, &vi, nullptr, &view), "vkCreateImageView for " + debug_name);
  img.view = Owned<VkImageView>(dev.device, view);
  name(VK_OBJECT_TYPE_IMAGE_VIEW, view, debug_name + ".view");
  return img;
}

Result<VkCommandBuffer> Gpu::Impl::beginOneShot() {
  VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  ai.commandPool = cmd_pool.get();
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  VkCommandBuffer cmd;
  OSSA_VK(vkAllocateCommandBuffers(dev.device, &ai, &cmd), "vkAllocateCommandBuffers");
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VkResult r = vkBeginCommandBuffer(cmd, &bi);
  if (r != VK_SUCCESS) {
    vkFreeCommandBuffers(dev.device, cmd_pool.get(), 1, &cmd);
    return vkError(r, "vkBeginCommandBuffer");
  }
  return cmd;
}

Status Gpu::Impl::endOneShot(VkCommandBuffer cmd) {
  VkResult r = vkEndCommandBuffer(cmd);
  if (r == VK_SUCCESS) {
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd;
    r = vkQueueSubmit(queue, 1, &si, VK_NULL_HANDLE);
    if (r == VK_SUCCESS) r = vkQueueWaitIdle(queue);
  }
  vkFreeCommandBuffers(dev.device, cmd_pool.get(), 1, &cmd);
  if (r != VK_SUCCESS) return vkError(r, "one-shot submit");
  return {};
}

Status Gpu::Impl::uploadToBuffer(Buffer& dst, const void* data, VkDeviceSize size) {
  auto staging = createBuffer(size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true, "ossa.staging");
  if (!staging) return staging.error();
  std::memcpy(staging->mapped, data, size);
  auto cmd = beginOneShot();
  if (!cmd) return cmd.error();
  VkBufferCopy copy{0, 0, size};
  vkCmdCopyBuffer(*cmd, staging->buffer.get(), dst.buffer.get(), 1, &copy);
  return endOneShot(*cmd);
}

Status Gpu::Impl::uploadToImage(Image& dst, const void* rgba, VkDeviceSize size) {
  auto staging = createBuffer(size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true, "ossa.staging");
  if (!staging) return staging.error();
  std::memcpy(staging->mapped, rgba, size);
  auto cmd = beginOneShot();
  if (!cmd) return cmd.error();
  VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = dst.image.get();
  b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  b.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  b.newLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
  b.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  vkCmdPipelineBarrier(*cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0,
                       nullptr, 1, &b);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {dst.width, dst.height, 1};
  vkCmdCopyBufferToImage(*cmd, staging->buffer.get(), dst.image.get(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                         &region);
  b.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
  b.newLayout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  b.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  b.dstAccessMask = VK_ACCESS_SHADER_READ_BIT;
  vkCmdPipelineBarrier(*cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT, 0, 0, nullptr, 0,
                       nullptr, 1, &b);
  return endOneShot(*cmd);
}

Status Gpu::Impl::createFrameSlots() {
  VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  ai.commandPool = cmd_pool.get();
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  auto dummy = createBuffer(16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true, "ossa.writeback_dummy");
  if (!dummy) return dummy.error();
  dummy_output = std::move(*dummy);
  for (int i = 0; i < kFramesInFlight; ++i) {
    FrameSlot& s = frames[i];
    OSSA_VK(vkAllocateCommandBuffers(dev.device, &ai, &s.cmd), "vkAllocateCommandBuffers");
    name(VK_OBJECT_TYPE_COMMAND_BUFFER, s.cmd, "ossa.frame" + std::to_string(i) + ".cmd");
    VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    fi.flags = VK_FENCE_CREATE_SIGNALED_BIT;
    VkFence f;
    OSSA_VK(vkCreateFence(dev.device, &fi, nullptr, &f), "vkCreateFence");
    s.fence = Owned<VkFence>(dev.device, f);
    name(VK_OBJECT_TYPE_FENCE, f, "ossa.frame" + std::to_string(i) + ".fence");
    VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VkSemaphore a, d;
    OSSA_VK(vkCreateSemaphore(dev.device, &si, nullptr, &a), "vkCreateSemaphore");
    s.image_acquired = Owned<VkSemaphore>(dev.device, a);
    OSSA_VK(vkCreateSemaphore(dev.device, &si, nullptr, &d), "vkCreateSemaphore");
    s.render_done = Owned<VkSemaphore>(dev.device, d);
    name(VK_OBJECT_TYPE_SEMAPHORE, a, "ossa.frame" + std::to_string(i) + ".acquired");
    name(VK_OBJECT_TYPE_SEMAPHORE, d, "ossa.frame" + std::to_string(i) + ".render_done");
    VkDescriptorSetAllocateInfo dai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    dai.descriptorPool = desc_pool.get();
    dai.descriptorSetCount = 1;
    VkDescriptorSetLayout l = set0_layout.get();
    dai.pSetLayouts = &l;
    OSSA_VK(vkAllocateDescriptorSets(dev.device, &dai, &s.set0), "vkAllocateDescriptorSets");
    name(VK_OBJECT_TYPE_DESCRIPTOR_SET, s.set0, "ossa.frame" + std::to_string(i) + ".set0");
    OSSA_TRY(ensurePalette(s, 256));
    OSSA_TRY(ensureLines(s, 256));
  }
  return {};
}

Status Gpu::Impl::ensurePalette(FrameSlot& slot, std::uint32_t count) {
  if (count <= slot.palette_capacity && slot.palette.buffer) return {};
  std::uint32_t cap = slot.palette_capacity ? slot.palette_capacity : 256;
  while (cap < count) cap *= 2;
  auto buf = createBuffer(VkDeviceSize(cap) * sizeof(mat4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true,
                          "ossa.joint_palette");
  if (!buf) return buf.error();  // the old buffer stays valid
  slot.palette = std::move(*buf);
  slot.palette_capacity = cap;
  counters.palette_capacity = cap;
  VkDescriptorBufferInfo infos[2] = {{slot.palette.buffer.get(), 0, VK_WHOLE_SIZE},
                                     {dummy_output.buffer.get(), 0, VK_WHOLE_SIZE}};
  VkWriteDescriptorSet w[2]{};
  for (int i = 0; i < 2; ++i) {
    w[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    w[i].dstSet = slot.set0;
    w[i].dstBinding = static_cast<std::uint32_t>(i);
    w[i].descriptorCount = 1;
    w[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    w[i].pBufferInfo = &infos[i];
  }
  vkUpdateDescriptorSets(dev.device, 2, w, 0, nullptr);
  return {};
}

Status Gpu::Impl::ensureLines(FrameSlot& slot, std::uint32_t count) {
  if (count <= slot.line_capacity && slot.lines.buffer) return {};
  std::uint32_t cap = slot.line_capacity ? slot.line_capacity : 256;
  while (cap < count) cap *= 2;
  auto buf = createBuffer(VkDeviceSize(cap) * sizeof(LineVertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, true,
                          "ossa.lines");
  if (!buf) return buf.error();
  slot.lines = std::move(*buf);
  slot.line_capacity = cap;
  return {};
}

Result<TextureHandle> Gpu::Impl::addTexture(const std::uint8_t* rgba, std::uint32_t w, std::uint32_t h,
                                            const std::string& debug_name) {
  auto tex = std::make_unique<GpuTexture>();
  auto img = createImage(w, h, VK_FORMAT_R8G8B8A8_UNORM, VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                         VK_IMAGE_ASPECT_COLOR_BIT, debug_name);
  if (!img) return img.error();
  tex->image = std::move(*img);
  OSSA_TRY(uploadToImage(tex->image, rgba, VkDeviceSize(w) * h * 4));
  VkDescriptorSetAllocateInfo dai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  dai.descriptorPool = desc_pool.get();
  dai.descriptorSetCount = 1;
  VkDescriptorSetLayout l = set1_layout.get();
  dai.pSetLayouts = &l;
  OSSA_VK(vkAllocateDescriptorSets(dev.device, &dai, &tex->set), "vkAllocateDescriptorSets (texture)");
  name(VK_OBJECT_TYPE_DESCRIPTOR_SET, tex->set, debug_name + ".set");
  VkDescriptorImageInfo ii{sampler.get(), tex->image.view.get(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  write.dstSet = tex->set;
  write.dstBinding = 0;
  write.descriptorCount = 1;
  write.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  write.pImageInfo = &ii;
  vkUpdateDescriptorSets(dev.device, 1, &write, 0, nullptr);
  textures.push_back(std::move(tex));
  return TextureHandle{static_cast<std::uint32_t>(textures.size())};
}

}  // namespace ossa::gpu
