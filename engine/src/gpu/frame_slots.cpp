// Frame slots: per-frame-in-flight command buffers, sync objects and data buffers.
#include "gpu/frame_slots.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "gpu/draw_data.hpp"
#include "ossa/gpu/gpu_types.hpp"

namespace ossa::gpu {

Status FrameSlots::create(Device& dev, PipelineCache& pipes, std::span<const SlotImageBinding> images,
                          const EnvironmentImages& environment) {
  if (images.size() > kMaxImageBindings) return makeError(Errc::invalid_argument, "too many image bindings in set 0");
  dev_ = &dev;
  pipes_ = &pipes;
  images_.assign(images.begin(), images.end());
  environment_ = &environment;
  for (std::uint32_t i = 0; i < kFramesInFlight; ++i) OSSA_TRY(createSlot(slots_[i], i));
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
  auto u = createBuffer(*dev_, sizeof(FrameUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true, tag + ".uniforms");
  if (!u) return u.error();
  s.uniforms = std::move(*u);
  bool grown = false;
  OSSA_TRY(grow(s.palette, 256, sizeof(mat4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "ossa.joint_palette", grown));
  OSSA_TRY(grow(s.output, 1, sizeof(vec4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "ossa.writeback", grown));
  OSSA_TRY(grow(s.draws, 64, sizeof(DrawData), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "ossa.draws", grown));
  OSSA_TRY(grow(s.lines, 256, sizeof(LineVertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, "ossa.lines", grown));
  OSSA_TRY(grow(s.morph, 256, sizeof(std::uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "ossa.morph_weights", grown));
  dev_->counters.palette_capacity = s.palette.capacity;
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

Status FrameSlots::grow(GrowableBuffer& b, std::uint32_t count, std::size_t element, VkBufferUsageFlags usage,
                        const char* debug_name, bool& grown) {
  if (count <= b.capacity && b.buffer.buffer) return {};
  std::uint32_t cap = b.capacity ? b.capacity : std::max<std::uint32_t>(count, 1);
  while (cap < count) cap *= 2;
  auto buf = createBuffer(*dev_, VkDeviceSize(cap) * element, usage, true, debug_name);
  if (!buf) return buf.error();  // the old buffer stays valid
  b.buffer = std::move(*buf);
  b.capacity = cap;
  grown = true;
  return {};
}

void FrameSlots::writeSet(const FrameSlot& s) {
  // The slot's buffers at bindings 0, 1, 2, 3 and 5; the environment's images at 6 and 7; the passes' images.
  const VkDescriptorBufferInfo buffers[5] = {{s.palette.buffer.buffer.get(), 0, VK_WHOLE_SIZE},
                                             {s.output.buffer.buffer.get(), 0, VK_WHOLE_SIZE},
                                             {s.uniforms.buffer.get(), 0, VK_WHOLE_SIZE},
                                             {s.draws.buffer.buffer.get(), 0, VK_WHOLE_SIZE},
                                             {s.morph.buffer.buffer.get(), 0, VK_WHOLE_SIZE}};
  constexpr std::uint32_t buffer_bindings[5] = {0, 1, 2, 3, 5};
  const VkDescriptorImageInfo environment[2] = {environment_->specular(), environment_->dfg()};
  std::array<VkWriteDescriptorSet, 7 + kMaxImageBindings> w{};
  std::uint32_t n = 0;
  const auto write = [&](std::uint32_t binding, VkDescriptorType type) -> VkWriteDescriptorSet& {
    VkWriteDescriptorSet& x = w[n++];
    x.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    x.dstSet = s.set0;
    x.dstBinding = binding;
    x.descriptorCount = 1;
    x.descriptorType = type;
    return x;
  };
  for (std::uint32_t i = 0; i < 5; ++i)
    write(buffer_bindings[i], i == 2 ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER).pBufferInfo =
        &buffers[i];
  for (std::uint32_t i = 0; i < 2; ++i) write(6 + i, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER).pImageInfo = &environment[i];
  for (const SlotImageBinding& b : images_) write(b.binding, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER).pImageInfo = &b.image;
  vkUpdateDescriptorSets(dev_->get(), n, w.data(), 0, nullptr);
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

Status FrameSlots::growAll(FrameSlot& slot, std::uint32_t palettes, std::uint32_t draws, std::uint32_t outputs,
                           std::uint32_t lines, std::uint32_t morph_words, bool& grown) {
  OSSA_TRY(grow(slot.palette, std::max<std::uint32_t>(palettes, 1), sizeof(mat4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                "ossa.joint_palette", grown));
  dev_->counters.palette_capacity = slot.palette.capacity;
  OSSA_TRY(grow(slot.draws, std::max<std::uint32_t>(draws, 1), sizeof(DrawData), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                "ossa.draws", grown));
  OSSA_TRY(grow(slot.output, std::max<std::uint32_t>(outputs, 1), sizeof(vec4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                "ossa.writeback", grown));
  OSSA_TRY(grow(slot.morph, std::max<std::uint32_t>(morph_words, 1), sizeof(std::uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                "ossa.morph_weights", grown));
  return grow(slot.lines, lines, sizeof(LineVertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, "ossa.lines", grown);
}

void FrameSlots::writeMorphs(FrameSlot& slot, const FrameDesc& frame) {
  // Per draw: (offset of its weights in this buffer, weights per instance); then every weight.
  auto* words = static_cast<std::uint32_t*>(slot.morph.buffer.mapped);
  const auto header = static_cast<std::uint32_t>(2 * frame.draws.size());
  for (std::size_t i = 0; i < frame.draws.size(); ++i) {
    words[2 * i] = header + frame.draws[i].morph_offset;
    words[2 * i + 1] = frame.draws[i].morph_stride;
  }
  if (!frame.morph_weights.empty()) std::memcpy(words + header, frame.morph_weights.data(), frame.morph_weights.size_bytes());
}

void FrameSlots::writeUniforms(FrameSlot& slot, const FrameDesc& frame) const {
  FrameUniforms u{};
  u.view_proj = frame.proj * frame.view;
  u.inv_view_proj = glm::inverse(u.view_proj);
  u.light_dir_env = vec4(frame.light_dir, frame.environment_intensity);
  u.light_color = vec4(frame.light_color, 0.0f);
  u.ground = frame.ground;
  u.ground_color = frame.ground_color;
  u.ground_normal = vec4(frame.ground_normal, 0.0f);
  u.eye = vec4(vec3(glm::inverse(frame.view)[3]), environment_->lastLevel());
  u.output_params = vec4(std::exp2(frame.exposure), float(static_cast<int>(frame.tonemap)),
                         frame.environment_background ? 1.0f : 0.0f, 0.0f);
  for (int i = 0; i < kShCoefficients; ++i) u.irradiance_sh[i] = vec4(environment_->irradianceSh()[i], 0.0f);
  std::memcpy(slot.uniforms.mapped, &u, sizeof(u));
}

Status FrameSlots::upload(FrameSlot& slot, const FrameDesc& frame, const FrameExtras& extras, const MeshTable& meshes,
                          const TextureTable& textures) {
  OSSA_TRY(check(frame, meshes, textures));
  const auto palettes = static_cast<std::uint32_t>(frame.palettes.size());
  const auto draws = static_cast<std::uint32_t>(frame.draws.size());
  bool grown = false;
  const auto morph_words = static_cast<std::uint32_t>(2 * frame.draws.size() + frame.morph_weights.size());
  const Status st = growAll(slot, palettes, draws, extras.output_vertices, static_cast<std::uint32_t>(frame.lines.size()),
                            morph_words, grown);
  if (grown) writeSet(slot);  // also after a failure: a buffer that did grow replaced the old one
  if (!st) return st.error();

  if (palettes) std::memcpy(slot.palette.buffer.mapped, frame.palettes.data(), frame.palettes.size_bytes());
  dev_->counters.palette_bytes_uploaded += frame.palettes.size_bytes();
  auto* table = static_cast<DrawData*>(slot.draws.buffer.mapped);
  for (std::uint32_t i = 0; i < draws; ++i) table[i] = drawDataOf(frame.draws[i]);
  writeMorphs(slot, frame);
  writeUniforms(slot, frame);
  if (!frame.lines.empty()) std::memcpy(slot.lines.buffer.mapped, frame.lines.data(), frame.lines.size_bytes());
  return {};
}

}  // namespace ossa::gpu
