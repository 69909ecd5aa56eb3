// Gpu: creation, meshes and textures, offscreen frames, GPU skinning read-back.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "gpu/gpu_impl.hpp"
#include "ossa/core/log.hpp"

namespace ossa::gpu {

Gpu::Gpu() : impl_(std::make_unique<Impl>()) {}
Gpu::~Gpu() = default;

Gpu::Impl::~Impl() {
  if (dev.device != VK_NULL_HANDLE) vkDeviceWaitIdle(dev.device);
}

bool Gpu::available() {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.apiVersion = VK_API_VERSION_1_1;
  VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ci.pApplicationInfo = &app;
  VkInstance inst = VK_NULL_HANDLE;
  if (vkCreateInstance(&ci, nullptr, &inst) != VK_SUCCESS) return false;
  std::uint32_t n = 0;
  vkEnumeratePhysicalDevices(inst, &n, nullptr);
  vkDestroyInstance(inst, nullptr);
  return n > 0;
}

Result<std::unique_ptr<Gpu>> Gpu::create(const GpuOptions& options) {
  std::unique_ptr<Gpu> gpu(new Gpu());
  Impl& m = *gpu->impl_;
  m.options = options;
  OSSA_TRY(m.createInstance());
  OSSA_TRY(m.pickDevice());
  OSSA_TRY(m.createDevice());
  OSSA_TRY(m.createLayouts());
  auto pass = m.createRenderPass(VK_FORMAT_R8G8B8A8_UNORM, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, "ossa.offscreen_pass");
  if (!pass) return pass.error();
  m.offscreen_pass = std::move(*pass);
  OSSA_TRY(m.createPipelines(m.offscreen_pipes, m.offscreen_pass.get(), "ossa.offscreen"));
  OSSA_TRY(m.createWritebackPipeline());
  OSSA_TRY(m.createFrameSlots());
  const std::uint8_t white[4] = {255, 255, 255, 255};
  auto tex = m.addTexture(white, 1, 1, "ossa.texture.white");
  if (!tex) return tex.error();
  if (options.window) OSSA_TRY(m.createSwapchain());
  return gpu;
}

std::string Gpu::deviceName() const { return impl_->props.deviceName; }
bool Gpu::validationEnabled() const { return impl_->validation; }
ValidationStats Gpu::validationStats() const {
  std::lock_guard lock(impl_->stats_mutex);
  return impl_->stats;
}
void Gpu::resetValidationStats() {
  std::lock_guard lock(impl_->stats_mutex);
  impl_->stats = {};
}
GpuCounters Gpu::counters() const { return impl_->counters; }
void Gpu::injectAllocationFailure(std::int64_t n) { impl_->allocations_before_failure = n < 0 ? -1 : n; }
void Gpu::injectDeviceLost(std::int64_t n) { impl_->submits_before_device_lost = n < 0 ? -1 : n; }
void Gpu::injectSwapchainFailure(std::int64_t n) { impl_->swapchains_before_failure = n < 0 ? -1 : n; }

Status Gpu::injectFailure(std::string_view spec) {
  const auto colon = spec.find(':');
  long long n = -1;
  if (colon != std::string_view::npos) {
    const std::string num(spec.substr(colon + 1));
    char* end = nullptr;
    n = std::strtoll(num.c_str(), &end, 10);
    if (num.empty() || *end != '\0' || n < 0) n = -1;
  }
  const std::string_view what = spec.substr(0, colon);
  if (n < 0 || (what != "allocation" && what != "device_lost" && what != "swapchain"))
    return makeError(Errc::invalid_argument, "failure injection must be allocation:N, device_lost:N or swapchain:N, got '" +
                                                 std::string(spec) + "'");
  if (what == "allocation") injectAllocationFailure(n);
  if (what == "device_lost") injectDeviceLost(n);
  if (what == "swapchain") injectSwapchainFailure(n);
  return {};
}
void Gpu::waitIdle() { vkDeviceWaitIdle(impl_->dev.device); }

Result<MeshHandle> Gpu::createMesh(const MeshData& mesh, std::span<const vec4> colors) {
  Impl& m = *impl_;
  if (mesh.positions.empty() || mesh.indices.empty())
    return makeError(Errc::invalid_argument, "mesh '" + mesh.name + "' has no vertices or no triangles");
  std::vector<Vertex> verts(mesh.positions.size());
  for (std::size_t i = 0; i < verts.size(); ++i) {
    Vertex& v = verts[i];
    std::memcpy(v.position, &mesh.positions[i], sizeof(v.position));
    vec3 n = i < mesh.normals.size() ? mesh.normals[i] : vec3(0, 1, 0);
    std::memcpy(v.normal, &n, sizeof(v.normal));
    vec2 uv = i < mesh.uvs.size() ? mesh.uvs[i] : vec2(0);
    std::memcpy(v.uv, &uv, sizeof(v.uv));
    vec4 c = i < colors.size() ? glm::clamp(colors[i], 0.0f, 1.0f) : vec4(1.0f);
    for (int k = 0; k < 4; ++k) v.color[k] = static_cast<std::uint8_t>(std::lround(c[k] * 255.0f));
    if (i < mesh.joints.size() && i < mesh.weights.size()) {
      for (int k = 0; k < 4; ++k) {
        v.joints[k] = mesh.joints[i][k];
        v.weights[k] = static_cast<std::uint16_t>(std::lround(glm::clamp(mesh.weights[i][k], 0.0f, 1.0f) * 65535.0f));
      }
    } else {
      v.joints[0] = v.joints[1] = v.joints[2] = v.joints[3] = 0;
      v.weights[0] = 65535;
      v.weights[1] = v.weights[2] = v.weights[3] = 0;
    }
  }
  for (std::uint32_t idx : mesh.indices)
    if (idx >= verts.size())
      return makeError(Errc::invalid_argument, "mesh '" + mesh.name + "' has an index past its vertices");
  auto g = std::make_unique<GpuMesh>();
  const std::string n = "ossa.mesh." + mesh.name;
  auto vb = m.createBuffer(verts.size() * sizeof(Vertex),
                           VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false, n + ".vertices");
  if (!vb) return vb.error();
  g->vertices = std::move(*vb);
  OSSA_TRY(m.uploadToBuffer(g->vertices, verts.data(), verts.size() * sizeof(Vertex)));
  auto ib = m.createBuffer(mesh.indices.size() * sizeof(std::uint32_t),
                           VK_BUFFER_USAGE_INDEX_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false, n + ".indices");
  if (!ib) return ib.error();
  g->indices = std::move(*ib);
  OSSA_TRY(m.uploadToBuffer(g->indices, mesh.indices.data(), mesh.indices.size() * sizeof(std::uint32_t)));
  g->vertex_count = static_cast<std::uint32_t>(verts.size());
  g->index_count = static_cast<std::uint32_t>(mesh.indices.size());
  m.meshes.push_back(std::move(g));
  return MeshHandle{static_cast<std::uint32_t>(m.meshes.size())};
}

std::uint32_t Gpu::meshVertexCount(MeshHandle mesh) const {
  if (!mesh || mesh.id > impl_->meshes.size()) return 0;
  return impl_->meshes[mesh.id - 1]->vertex_count;
}

Result<TextureHandle> Gpu::createTexture(const ImageData& image) {
  if (!image.found || image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4)
    return makeError(Errc::invalid_argument, "image '" + image.name + "' has no pixels");
  return impl_->addTexture(image.rgba.data(), static_cast<std::uint32_t>(image.width),
                           static_cast<std::uint32_t>(image.height), "ossa.texture." + image.name);
}

Status Gpu::Impl::waitSlot(FrameSlot& slot) {
  if (!slot.submitted) return {};
  VkFence f = slot.fence.get();
  OSSA_VK(vkWaitForFences(dev.device, 1, &f, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  slot.submitted = false;
  return {};
}

Status Gpu::Impl::ensureOffscreen(int w, int h) {
  if (offscreen.width == w && offscreen.height == h && offscreen.framebuffer) return {};
  vkDeviceWaitIdle(dev.device);
  OffscreenTarget t;
  auto color = createImage(std::uint32_t(w), std::uint32_t(h), VK_FORMAT_R8G8B8A8_UNORM,
                           VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                           VK_IMAGE_ASPECT_COLOR_BIT, "ossa.offscreen.color");
  if (!color) return color.error();
  t.color = std::move(*color);
  auto depth = createImage(std::uint32_t(w), std::uint32_t(h), VK_FORMAT_D32_SFLOAT,
                           VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT,
                           "ossa.offscreen.depth");
  if (!depth) return depth.error();
  t.depth = std::move(*depth);
  VkImageView views[2] = {t.color.view.get(), t.depth.view.get()};
  VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
  fi.renderPass = offscreen_pass.get();
  fi.attachmentCount = 2;
  fi.pAttachments = views;
  fi.width = std::uint32_t(w);
  fi.height = std::uint32_t(h);
  fi.layers = 1;
  VkFramebuffer fb;
  OSSA_VK(vkCreateFramebuffer(dev.device, &fi, nullptr, &fb), "vkCreateFramebuffer");
  t.framebuffer = Owned<VkFramebuffer>(dev.device, fb);
  name(VK_OBJECT_TYPE_FRAMEBUFFER, fb, "ossa.offscreen.framebuffer");
  auto rb = createBuffer(VkDeviceSize(w) * h * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, "ossa.offscreen.readback");
  if (!rb) return rb.error();
  t.readback = std::move(*rb);
  t.width = w;
  t.height = h;
  offscreen = std::move(t);
  return {};
}

Status Gpu::Impl::uploadFrameData(FrameSlot& slot, const FrameDesc& frame) {
  const auto count = static_cast<std::uint32_t>(frame.palettes.size());
  for (const DrawItem& d : frame.draws) {
    const std::uint64_t need = std::uint64_t(d.palette_offset) + std::uint64_t(d.joint_count) * d.instance_count;
    if (need > count)
      return makeError(Errc::invalid_argument, "draw reads palette entries past FrameDesc::palettes");
    if (!d.mesh || d.mesh.id > meshes.size()) return makeError(Errc::invalid_argument, "draw with an invalid mesh");
    if (d.texture.id > textures.size()) return makeError(Errc::invalid_argument, "draw with an invalid texture");
  }
  OSSA_TRY(ensurePalette(slot, std::max<std::uint32_t>(count, 1)));
  if (count) std::memcpy(slot.palette.mapped, frame.palettes.data(), frame.palettes.size_bytes());
  counters.palette_bytes_uploaded += frame.palettes.size_bytes();
  if (!frame.lines.empty()) {
    OSSA_TRY(ensureLines(slot, static_cast<std::uint32_t>(frame.lines.size())));
    std::memcpy(slot.lines.mapped, frame.lines.data(), frame.lines.size_bytes());
  }
  return {};
}

Status Gpu::Impl::beginScenePass(VkCommandBuffer cmd, VkRenderPass pass, VkFramebuffer framebuffer, VkExtent2D extent,
                                 vec4 clear) {
  OSSA_VK(vkResetCommandBuffer(cmd, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  OSSA_VK(vkBeginCommandBuffer(cmd, &bi), "vkBeginCommandBuffer");
  VkClearValue clears[2];
  clears[0].color = {{clear.r, clear.g, clear.b, clear.a}};
  clears[1].depthStencil = {1.0f, 0};
  VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  rp.renderPass = pass;
  rp.framebuffer = framebuffer;
  rp.renderArea = {{0, 0}, extent};
  rp.clearValueCount = 2;
  rp.pClearValues = clears;
  vkCmdBeginRenderPass(cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
  return {};
}

Status Gpu::Impl::recordScene(VkCommandBuffer cmd, FrameSlot& slot, const PipelineSet& pipes, const FrameDesc& frame,
                              VkExtent2D extent) {
  VkViewport vp{0.0f, 0.0f, float(extent.width), float(extent.height), 0.0f, 1.0f};
  VkRect2D scissor{{0, 0}, extent};
  vkCmdSetViewport(cmd, 0, 1, &vp);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
  DrawConstants pc{};
  pc.view_proj = frame.proj * frame.view;
  pc.light_dir_ambient = vec4(frame.light_dir, frame.ambient);
  const int cull = frame.cull_back_faces ? 0 : 1;
  VkPipeline bound = VK_NULL_HANDLE;
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_layout.get(), 0, 1, &slot.set0, 0, nullptr);
  for (const DrawItem& d : frame.draws) {
    VkPipeline p = d.skinned ? pipes.skinned[cull].get() : pipes.statics[cull].get();
    if (p != bound) {
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p);
      bound = p;
    }
    const GpuTexture& tex = *textures[d.texture ? d.texture.id - 1 : 0];
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_layout.get(), 1, 1, &tex.set, 0, nullptr);
    pc.base_color = d.base_color;
    pc.palette_offset = d.palette_offset;
    pc.joint_count = d.joint_count;
    pc.textured = d.texture ? 1u : 0u;
    vkCmdPushConstants(cmd, pipeline_layout.get(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                       sizeof(pc), &pc);
    const GpuMesh& mesh = *meshes[d.mesh.id - 1];
    VkDeviceSize zero = 0;
    VkBuffer vb = mesh.vertices.buffer.get();
    vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &zero);
    vkCmdBindIndexBuffer(cmd, mesh.indices.buffer.get(), 0, VK_INDEX_TYPE_UINT32);
    vkCmdDrawIndexed(cmd, mesh.index_count, d.instance_count, 0, 0, 0);
  }
  if (!frame.lines.empty()) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipes.lines.get());
    vkCmdPushConstants(cmd, line_layout.get(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                       sizeof(pc), &pc);
    VkDeviceSize zero = 0;
    VkBuffer lb = slot.lines.buffer.get();
    vkCmdBindVertexBuffers(cmd, 0, 1, &lb, &zero);
    vkCmdDraw(cmd, static_cast<std::uint32_t>(frame.lines.size()), 1, 0, 0);
  }
  return {};
}

Status Gpu::renderOffscreen(const FrameDesc& frame, int width, int height, ImageRgba8* out) {
  Impl& m = *impl_;
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
    return makeError(Errc::invalid_argument, "offscreen size must be 1..16384 pixels per side");
  OSSA_TRY(m.ensureOffscreen(width, height));
  FrameSlot& slot = m.frames[m.frame_index];
  m.frame_index = (m.frame_index + 1) % kFramesInFlight;
  OSSA_TRY(m.waitSlot(slot));
  OSSA_TRY(m.uploadFrameData(slot, frame));

  VkCommandBuffer cmd = slot.cmd;
  OSSA_TRY(m.beginScenePass(cmd, m.offscreen_pass.get(), m.offscreen.framebuffer.get(),
                            {std::uint32_t(width), std::uint32_t(height)}, frame.clear_color));
  OSSA_TRY(m.recordScene(cmd, slot, m.offscreen_pipes, frame, {std::uint32_t(width), std::uint32_t(height)}));
  vkCmdEndRenderPass(cmd);
  if (out) {
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {std::uint32_t(width), std::uint32_t(height), 1};
    vkCmdCopyImageToBuffer(cmd, m.offscreen.color.image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                           m.offscreen.readback.buffer.get(), 1, &region);
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0,
                         nullptr);
  }
  OSSA_VK(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
  VkFence f = slot.fence.get();
  OSSA_VK(vkResetFences(m.dev.device, 1, &f), "vkResetFences");
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cmd;
  if (Impl::injected(m.submits_before_device_lost))
    return vkError(VK_ERROR_DEVICE_LOST, "vkQueueSubmit (injected failure)");
  OSSA_VK(vkQueueSubmit(m.queue, 1, &si, f), "vkQueueSubmit");
  slot.submitted = true;
  if (out) {
    OSSA_TRY(m.waitSlot(slot));
    out->width = width;
    out->height = height;
    out->pixels.resize(static_cast<std::size_t>(width) * height * 4);
    std::memcpy(out->pixels.data(), m.offscreen.readback.mapped, out->pixels.size());
  }
  return {};
}

Result<std::vector<vec3>> Gpu::skinOnGpu(MeshHandle mesh, std::span<const mat4> palette) {
  Impl& m = *impl_;
  if (!m.writeback)
    return makeError(Errc::unsupported, "device lacks vertexPipelineStoresAndAtomics; GPU read-back unavailable");
  if (!mesh || mesh.id > m.meshes.size()) return makeError(Errc::invalid_argument, "skinOnGpu: invalid mesh");
  if (palette.empty()) return makeError(Errc::invalid_argument, "skinOnGpu: empty palette");
  const GpuMesh& gm = *m.meshes[mesh.id - 1];
  vkDeviceWaitIdle(m.dev.device);
  for (auto& s : m.frames) s.submitted = false;
  auto pal = m.createBuffer(palette.size_bytes(), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true, "ossa.pose.palette");
  if (!pal) return pal.error();
  std::memcpy(pal->mapped, palette.data(), palette.size_bytes());
  auto outb = m.createBuffer(VkDeviceSize(gm.vertex_count) * sizeof(vec4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true,
                             "ossa.pose.out");
  if (!outb) return outb.error();
  VkDescriptorSetAllocateInfo dai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  dai.descriptorPool = m.desc_pool.get();
  dai.descriptorSetCount = 1;
  VkDescriptorSetLayout l = m.set0_layout.get();
  dai.pSetLayouts = &l;
  VkDescriptorSet set;
  OSSA_VK(vkAllocateDescriptorSets(m.dev.device, &dai, &set), "vkAllocateDescriptorSets (pose)");
  VkDescriptorBufferInfo infos[2] = {{pal->buffer.get(), 0, VK_WHOLE_SIZE}, {outb->buffer.get(), 0, VK_WHOLE_SIZE}};
  VkWriteDescriptorSet w[2]{};
  for (int i = 0; i < 2; ++i) {
    w[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    w[i].dstSet = set;
    w[i].dstBinding = std::uint32_t(i);
    w[i].descriptorCount = 1;
    w[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    w[i].pBufferInfo = &infos[i];
  }
  vkUpdateDescriptorSets(m.dev.device, 2, w, 0, nullptr);
  OSSA_TRY(m.ensureOffscreen(std::max(m.offscreen.width, 1), std::max(m.offscreen.height, 1)));
  auto cmd = m.beginOneShot();
  if (!cmd) return cmd.error();
  VkClearValue clears[2]{};
  clears[1].depthStencil = {1.0f, 0};
  VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  rp.renderPass = m.offscreen_pass.get();
  rp.framebuffer = m.offscreen.framebuffer.get();
  rp.renderArea = {{0, 0}, {std::uint32_t(m.offscreen.width), std::uint32_t(m.offscreen.height)}};
  rp.clearValueCount = 2;
  rp.pClearValues = clears;
  vkCmdBeginRenderPass(*cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
  vkCmdBindPipeline(*cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.writeback.get());
  vkCmdBindDescriptorSets(*cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.pipeline_layout.get(), 0, 1, &set, 0, nullptr);
  vkCmdBindDescriptorSets(*cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.pipeline_layout.get(), 1, 1, &m.textures[0]->set, 0,
                          nullptr);
  DrawConstants pc{};
  pc.view_proj = mat4(1.0f);
  pc.joint_count = static_cast<std::uint32_t>(palette.size());
  vkCmdPushConstants(*cmd, m.pipeline_layout.get(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                     sizeof(pc), &pc);
  VkDeviceSize zero = 0;
  VkBuffer vb = gm.vertices.buffer.get();
  vkCmdBindVertexBuffers(*cmd, 0, 1, &vb, &zero);
  vkCmdDraw(*cmd, gm.vertex_count, 1, 0, 0);
  vkCmdEndRenderPass(*cmd);
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
  mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(*cmd, VK_PIPELINE_STAGE_VERTEX_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0,
                       nullptr);
  Status st = m.endOneShot(*cmd);
  vkFreeDescriptorSets(m.dev.device, m.desc_pool.get(), 1, &set);
  if (!st) return st.error();
  std::vector<vec3> result(gm.vertex_count);
  const auto* src = static_cast<const vec4*>(outb->mapped);
  for (std::uint32_t i = 0; i < gm.vertex_count; ++i) result[i] = vec3(src[i]);
  return result;
}

}  // namespace ossa::gpu
