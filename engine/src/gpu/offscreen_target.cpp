// OffscreenTarget: colour + depth images, framebuffer, read-back buffer.
#include "gpu/offscreen_target.hpp"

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
  const VkExtent2D extent{std::uint32_t(w), std::uint32_t(h)};
  auto color = createImage(*dev_, extent.width, extent.height, kColorFormat,
                           VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                           VK_IMAGE_ASPECT_COLOR_BIT, "ossa.offscreen.color");
  if (!color) return color.error();
  auto images = createColorDepthImages(*dev_, extent, kColorFormat, samples_, "ossa.offscreen");
  if (!images) return images.error();
  auto framebuffer = images->framebuffer(*dev_, pass_.get(), color->view.get(), extent, "ossa.offscreen.framebuffer");
  if (!framebuffer) return framebuffer.error();
  auto rb = createReadback(*dev_, extent, "ossa.offscreen.readback");
  if (!rb) return rb.error();
  // Only now, with everything made, the old target goes.
  framebuffer_ = std::move(*framebuffer);
  color_ = std::move(*color);
  images_ = std::move(*images);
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
  if (read_back_) recordReadback(cmd, color_.image.get(), frame.extent, readback_);
  // Copies and vertex-shader stores (write-back) become visible to the host.
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_SHADER_WRITE_BIT;
  mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_VERTEX_SHADER_BIT,
                       VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
}

void OffscreenTarget::readBack(ImageRgba8& out) const {
  copyReadback(readback_, {std::uint32_t(width_), std::uint32_t(height_)}, out);
}

}  // namespace ossa::gpu

