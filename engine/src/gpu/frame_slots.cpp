// Frame slots: per-frame-in-flight command buffers, sync objects and data buffers.
#include "gpu/frame_slots.hpp"

#include <algorithm>
#include <string>

namespace ossa::gpu {

Status FrameSlots::create(Device& dev, PipelineCache& pipes, const FrameDecls& decls) {
  if (decls.bindings.size() > kMaxBindings) return makeError(Errc::invalid_argument, "too many bindings in set 0");
  dev_ = &dev;
  pipes_ = &pipes;
  decls_ = decls;
  for (std::uint32_t i = 0; i < kFramesInFlight; ++i) OSSA_TRY(createSlot(slots_[i], i));
  return {};
}

FrameBufferHandle FrameSlots::find(std::string_view name) const {
  for (std::size_t i = 0; i < decls_.buffers.size(); ++i)
    if (name == decls_.buffers[i].desc.name) return {static_cast<std::uint32_t>(i)};
  return {};
}

void FrameSlots::rewriteSets() {
  for (const FrameSlot& s : slots_) writeSet(s);
}

Status FrameSlots::createSlot(FrameSlot& s, std::uint32_t i) {
  VkDevice d = dev_->get();
  const std::string tag = "ossa.frame" + std::to_string(i);
  s.index = i;
  VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  ai.commandPool = dev_->commandPool();
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  OSSA_VK(vkAllocateCommandBuffers(d, &ai, &s.cmd), "vkAllocateCommandBuffers");
  dev_->name(VK_OBJECT_TYPE_COMMAND_BUFFER, s.cmd, tag + ".cmd");
  VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  fi.flags = VK_FENCE_CREATE_SIGNALED_BIT;
  VkFence f;
  OSSA_VK(vkCreateFence(d, &fi, nullptr, &f), "vkCreateFence");
  s.fence = Owned<VkFence>(d, f);
  dev_->name(VK_OBJECT_TYPE_FENCE, f, tag + ".fence");
  VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  VkSemaphore a, r;
  OSSA_VK(vkCreateSemaphore(d, &si, nullptr, &a), "vkCreateSemaphore");
  s.image_acquired = Owned<VkSemaphore>(d, a);
  OSSA_VK(vkCreateSemaphore(d, &si, nullptr, &r), "vkCreateSemaphore");
  s.render_done = Owned<VkSemaphore>(d, r);
  dev_->name(VK_OBJECT_TYPE_SEMAPHORE, a, tag + ".acquired");
  dev_->name(VK_OBJECT_TYPE_SEMAPHORE, r, tag + ".render_done");
  auto set = pipes_->allocateSet(pipes_->frameSetLayout(), tag + ".set0");
  if (!set) return set.error();
  s.set0 = *set;
  s.buffers.resize(decls_.buffers.size());
  bool grown = false;
  for (std::size_t b = 0; b < decls_.buffers.size(); ++b)
    OSSA_TRY(grow(s.buffers[b], decls_.buffers[b], decls_.buffers[b].desc.initial_capacity, grown));
  writeSet(s);
  return {};
}

Status FrameSlots::wait(FrameSlot& slot) {
  if (!slot.submitted) return {};
  VkFence f = slot.fence.get();
  OSSA_VK(vkWaitForFences(dev_->get(), 1, &f, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  slot.submitted = false;
  return {};
}

Status FrameSlots::grow(GrowableBuffer& b, const FrameBufferDecl& decl, std::uint32_t count, bool& grown) {
  count = std::max<std::uint32_t>(count, 1);
  if (count <= b.capacity && b.buffer.buffer) return {};
  std::uint32_t cap = b.capacity ? b.capacity : count;
  while (cap < count) cap *= 2;
  auto buf = createBuffer(*dev_, VkDeviceSize(cap) * decl.desc.element_size, decl.usage, true,
                          std::string("ossa.") + decl.desc.name);
  if (!buf) return buf.error();  // the old buffer stays valid
  b.buffer = std::move(*buf);
  b.capacity = cap;
  grown = true;
  return {};
}

void FrameSlots::writeSet(const FrameSlot& s) {
  std::array<VkDescriptorBufferInfo, kMaxBindings> buffers{};
  std::array<VkDescriptorImageInfo, kMaxBindings> images{};
  std::array<VkWriteDescriptorSet, kMaxBindings> w{};
  for (std::size_t i = 0; i < decls_.bindings.size(); ++i) {
    const Set0Binding& b = decls_.bindings[i];
    VkWriteDescriptorSet& x = w[i];
    x.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    x.dstSet = s.set0;
    x.dstBinding = b.binding;
    x.descriptorCount = 1;
    x.descriptorType = b.type;
    if (b.buffer.valid()) {
      buffers[i] = {s.buffer(b.buffer).buffer.buffer.get(), 0, VK_WHOLE_SIZE};
      x.pBufferInfo = &buffers[i];
    } else {
      images[i] = b.image();
      x.pImageInfo = &images[i];
    }
  }
  vkUpdateDescriptorSets(dev_->get(), static_cast<std::uint32_t>(decls_.bindings.size()), w.data(), 0, nullptr);
}

Status FrameSlots::check(const FrameDesc& frame, const MeshTable& meshes, const TextureTable& textures) {
  const auto count = static_cast<std::uint64_t>(frame.palettes.size());
  for (const DrawItem& d : frame.draws) {
    const std::uint64_t need = std::uint64_t(d.palette_offset) + std::uint64_t(d.joint_count) * d.instance_count;
    if (need > count) return makeError(Errc::invalid_argument, "draw reads palette entries past FrameDesc::palettes");
    const GpuMesh* mesh = meshes.find(d.mesh);
    if (!mesh) return makeError(Errc::invalid_argument, "draw with an invalid or destroyed mesh");
    if (d.morph_stride > 0 && (d.morph_stride < mesh->morph_channels ||
                               std::uint64_t(d.morph_offset) + std::uint64_t(d.morph_stride) * d.instance_count >
                                   frame.morph_weights.size()))
      return makeError(Errc::invalid_argument, "draw reads morph weights past FrameDesc::morph_weights or its mesh's channels");
    if (auto set = textures.materialSet(d); !set) return set.error();  // made here, bound by recordMeshDraws
  }
  return {};
}

Status FrameSlots::growAll(FrameSlot& slot, const FrameDesc& frame, const FrameExtras& extras, bool& grown) {
  for (std::size_t b = 0; b < decls_.buffers.size(); ++b) {
    const FrameBufferDecl& d = decls_.buffers[b];
    OSSA_TRY(grow(slot.buffers[b], d, d.desc.count ? d.desc.count(frame, extras) : d.desc.initial_capacity, grown));
  }
  return {};
}

Status FrameSlots::upload(FrameSlot& slot, const FrameDesc& frame, const FrameExtras& extras, const MeshTable& meshes,
                          const TextureTable& textures) {
  OSSA_TRY(check(frame, meshes, textures));
  bool grown = false;
  const Status st = growAll(slot, frame, extras, grown);
  if (grown) writeSet(slot);  // also after a failure: a buffer that did grow replaced the old one
  if (!st) return st.error();
  for (std::size_t b = 0; b < decls_.buffers.size(); ++b) {
    const FrameBufferDesc& d = decls_.buffers[b].desc;
    if (d.fill) d.fill({slot.buffers[b].buffer.mapped, slot.buffers[b].capacity}, frame);
  }
  return {};
}

}  // namespace ossa::gpu
