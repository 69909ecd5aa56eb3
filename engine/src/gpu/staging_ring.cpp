// StagingRing: one mapped ring buffer, batches of copies, a fence per batch.
#include "gpu/staging_ring.hpp"

#include <algorithm>
#include <cstring>

namespace ossa::gpu {

StagingRing::~StagingRing() {
  if (!dev_) return;
  if (open_) drop(*open_);
  for (Batch& b : in_flight_) drop(b);
}

void StagingRing::drop(Batch& b) {
  if (b.cmd != VK_NULL_HANDLE) vkFreeCommandBuffers(dev_->get(), dev_->commandPool(), 1, &b.cmd);
  b.cmd = VK_NULL_HANDLE;
  b.own_staging.clear();
  if (b.fence) spare_fences_.push_back(std::move(b.fence));
}

Status StagingRing::create(Device& dev, VkDeviceSize capacity) {
  dev_ = &dev;
  alignment_ = std::max<VkDeviceSize>(16, dev.properties().limits.optimalBufferCopyOffsetAlignment);
  auto ring = createBuffer(dev, capacity, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true, "ossa.staging_ring");
  if (!ring) return ring.error();
  ring_ = std::move(*ring);
  return {};
}

Result<VkCommandBuffer> StagingRing::commands() {
  if (open_) return open_->cmd;
  VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  ai.commandPool = dev_->commandPool();
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  VkCommandBuffer cmd;
  OSSA_VK(vkAllocateCommandBuffers(dev_->get(), &ai, &cmd), "vkAllocateCommandBuffers for the upload batch");
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  if (VkResult r = vkBeginCommandBuffer(cmd, &bi); r != VK_SUCCESS) {
    vkFreeCommandBuffers(dev_->get(), dev_->commandPool(), 1, &cmd);
    return vkError(r, "vkBeginCommandBuffer for the upload batch");
  }
  dev_->name(VK_OBJECT_TYPE_COMMAND_BUFFER, cmd, "ossa.upload_batch");
  open_.emplace();
  open_->cmd = cmd;
  return cmd;
}

Result<Staged> StagingRing::stage(const void* data, VkDeviceSize size) {
  if (size > ring_.size) {
    auto own = createBuffer(*dev_, size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true, "ossa.staging");
    if (!own) return own.error();
    auto cmd = commands();
    if (!cmd) return cmd.error();
    std::memcpy(own->mapped, data, size);
    const VkBuffer buffer = own->buffer.get();
    open_->own_staging.push_back(std::move(*own));
    return Staged{*cmd, buffer, 0};
  }
  VkDeviceSize offset = (head_ + alignment_ - 1) / alignment_ * alignment_;
  if (offset + size > ring_.size) {  // full: every batch done, then from the start
    OSSA_TRY(submit());
    OSSA_TRY(waitAll());
    offset = 0;
  }
  auto cmd = commands();
  if (!cmd) return cmd.error();
  std::memcpy(static_cast<char*>(ring_.mapped) + offset, data, size);
  head_ = offset + size;
  return Staged{*cmd, ring_.buffer.get(), offset};
}

Result<Owned<VkFence>> StagingRing::fence() {
  if (!spare_fences_.empty()) {
    Owned<VkFence> f = std::move(spare_fences_.back());
    spare_fences_.pop_back();
    VkFence h = f.get();
    OSSA_VK(vkResetFences(dev_->get(), 1, &h), "vkResetFences for the upload batch");
    return f;
  }
  VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence h;
  OSSA_VK(vkCreateFence(dev_->get(), &fi, nullptr, &h), "vkCreateFence for the upload batch");
  dev_->name(VK_OBJECT_TYPE_FENCE, h, "ossa.upload_batch.fence");
  return Owned<VkFence>(dev_->get(), h);
}

Status StagingRing::submit() {
  if (!open_) return {};
  Batch b = std::move(*open_);
  open_.reset();
  // Everything the batch wrote is visible to whatever later submissions do with it.
  VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  barrier.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  barrier.dstAccessMask = VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT;
  vkCmdPipelineBarrier(b.cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, 0, 1, &barrier, 0,
                       nullptr, 0, nullptr);
  VkResult r = vkEndCommandBuffer(b.cmd);
  auto f = r == VK_SUCCESS ? fence() : Result<Owned<VkFence>>(vkError(r, "vkEndCommandBuffer for the upload batch"));
  if (f) {
    b.fence = std::move(*f);
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &b.cmd;
    r = vkQueueSubmit(dev_->queue(), 1, &si, b.fence.get());
    if (r == VK_SUCCESS) {
      ++submitted_;
      in_flight_.push_back(std::move(b));
      return {};
    }
    f = vkError(r, "vkQueueSubmit for the upload batch");
  }
  drop(b);
  return f.error();
}

void StagingRing::retire() {
  while (!in_flight_.empty() && vkGetFenceStatus(dev_->get(), in_flight_.front().fence.get()) == VK_SUCCESS) {
    drop(in_flight_.front());
    in_flight_.pop_front();
  }
  if (in_flight_.empty() && !open_) head_ = 0;  // nothing reads the ring: start over
}

Status StagingRing::waitAll() {
  std::vector<VkFence> fences;
  for (const Batch& b : in_flight_) fences.push_back(b.fence.get());
  if (!fences.empty())
    OSSA_VK(vkWaitForFences(dev_->get(), static_cast<std::uint32_t>(fences.size()), fences.data(), VK_TRUE, UINT64_MAX),
            "vkWaitForFences for the upload batches");
  retire();
  return {};
}

Status StagingRing::flush() {
  OSSA_TRY(submit());
  retire();
  return {};
}

Status StagingRing::finish() {
  OSSA_TRY(submit());
  return waitAll();
}

}  // namespace ossa::gpu
