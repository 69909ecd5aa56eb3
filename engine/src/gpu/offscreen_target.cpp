// OffscreenTarget: colour + depth images, framebuffer, read-back buffer.
#include "gpu/offscreen_target.hpp"

#include <cstring>

namespace ossa::gpu {

Status OffscreenTarget::create(Device& dev, PipelineCache& pipes, VkSampleCountFlagBits samples) {
  dev_ = &dev;
  pipes_ = &pipes;
  return setSamples(samples);
}

Status OffscreenTarget::setSamples(VkSampleCountFlagBits samples) {
  if (pass_ && samples == samples_) return {};
  dev_->waitIdle();
  if (auto st = replaceColorDepthPass(*dev_, *pipes_, kColorFormat, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, samples,
                                      "ossa.offscreen_pass", "ossa.offscreen", pass_, pipelines_);
      !st)
    return st;
  samples_ = samples;
  framebuffer_.reset();  // the images follow at the next resize()
  return {};
}

Status OffscreenTarget::resize(int w, int h) {
  if (width_ == w && height_ == h && framebuffer_) return {};
  dev_->waitIdle();
  const auto uw = std::uint32_t(w), uh = std::uint32_t(h);
  const bool msaa = samples_ != VK_SAMPLE_COUNT_1_BIT;
  auto color = createImage(*dev_, uw, uh, kColorFormat,
                           VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                           VK_IMAGE_ASPECT_COLOR_BIT, "ossa.offscreen.color");
  if (!color) return color.error();
  Image msaa_color;
  if (msaa) {
    auto mc = createImage(*dev_, uw, uh, kColorFormat,
                          VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSIENT_ATTACHMENT_BIT,
                          VK_IMAGE_ASPECT_COLOR_BIT, "ossa.offscreen.color_msaa", 1, samples_);
    if (!mc) return mc.error();
    msaa_color = std::move(*mc);
  }
  auto depth = createImage(*dev_, uw, uh, VK_FORMAT_D32_SFLOAT, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                           VK_IMAGE_ASPECT_DEPTH_BIT, "ossa.offscreen.depth", 1, samples_);
  if (!depth) return depth.error();
  // Attachment order of createColorDepthPass: (msaa colour, depth, resolve) or (colour, depth).
  VkImageView views[3] = {msaa ? msaa_color.view.get() : color->view.get(), depth->view.get(), color->view.get()};
  VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
  fi.renderPass = pass_.get();
  fi.attachmentCount = msaa ? 3 : 2;
  fi.pAttachments = views;
  fi.width = uw;
  fi.height = uh;
  fi.layers = 1;
  VkFramebuffer fb;
  OSSA_VK(vkCreateFramebuffer(dev_->get(), &fi, nullptr, &fb), "vkCreateFramebuffer");
  Owned<VkFramebuffer> framebuffer(dev_->get(), fb);
  dev_->name(VK_OBJECT_TYPE_FRAMEBUFFER, fb, "ossa.offscreen.framebuffer");
  auto rb = createBuffer(*dev_, VkDeviceSize(w) * h * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true,
                         "ossa.offscreen.readback");
  if (!rb) return rb.error();
  // Only now, with everything made, the old target goes.
  framebuffer_ = std::move(framebuffer);
  color_ = std::move(*color);
  msaa_color_ = std::move(msaa_color);
  depth_ = std::move(*depth);
  readback_ = std::move(*rb);
  width_ = w;
  height_ = h;
  return {};
}

Result<bool> OffscreenTarget::acquire(FrameSlot&, TargetFrame& out) {
  out.pass = pass_.get();
  out.framebuffer = framebuffer_.get();
  out.extent = {std::uint32_t(width_), std::uint32_t(height_)};
  out.pipelines = pipelines_;
  out.overlay = false;
  return true;
}

void OffscreenTarget::finish(VkCommandBuffer cmd, const TargetFrame& frame) {
  if (read_back_) {
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {frame.extent.width, frame.extent.height, 1};
    vkCmdCopyImageToBuffer(cmd, color_.image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_.buffer.get(), 1,
                           &region);
  }
  // Copies and vertex-shader stores (write-back) become visible to the host.
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_SHADER_WRITE_BIT;
  mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_VERTEX_SHADER_BIT,
                       VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
}

void OffscreenTarget::readBack(ImageRgba8& out) const {
  out.width = width_;
  out.height = height_;
  out.pixels.resize(static_cast<std::size_t>(width_) * height_ * 4);
  std::memcpy(out.pixels.data(), readback_.mapped, out.pixels.size());
}

}  // namespace ossa::gpu

