#pragma once
// OffscreenTarget: an sRGB RGBA8 colour image and a depth image of one size
// (multisampled colour + depth resolved into the single-sampled colour when the
// target draws more than one sample per pixel), the render pass that leaves the
// colour ready to copy, and a host-visible buffer the colour is copied into when
// the frame is to be read back.
#include "gpu/render_target.hpp"

namespace ossa::gpu {

class OffscreenTarget final : public RenderTarget {
 public:
  /// The render pass and its pipelines for `samples` per pixel (the images come with the first resize()).
  Status create(Device& dev, PipelineCache& pipes, VkSampleCountFlagBits samples);
  /// Changes the samples per pixel (a new render pass and pipelines; images at the next resize()).
  Status setSamples(VkSampleCountFlagBits samples);
  VkSampleCountFlagBits samples() const { return samples_; }
  /// (Re)creates the images at w x h when the size changed (waits for the device then).
  Status resize(int w, int h);
  /// Whether the next frames copy their colour into the read-back buffer.
  void setReadBack(bool on) { read_back_ = on; }
  /// Copies the last read-back frame into `out` (after its slot's fence).
  void readBack(ImageRgba8& out) const;
  int width() const { return width_; }
  int height() const { return height_; }

  Result<bool> acquire(FrameSlot& slot, TargetFrame& out) override;
  void finish(VkCommandBuffer cmd, const TargetFrame& frame) override;
  Status present(const TargetFrame&) override { return {}; }

  /// The colour format of every offscreen frame (sRGB: what is read back is what a display shows).
  static constexpr VkFormat kColorFormat = VK_FORMAT_R8G8B8A8_SRGB;

 private:
  Device* dev_ = nullptr;
  PipelineCache* pipes_ = nullptr;
  const PipelineSet* pipelines_ = nullptr;
  VkSampleCountFlagBits samples_ = VK_SAMPLE_COUNT_1_BIT;
  Owned<VkRenderPass> pass_;
  Image color_;       ///< single-sampled: the resolve target, read back
  ColorDepthImages images_;  ///< multisampled colour (samples_ > 1 only) and depth
  Owned<VkFramebuffer> framebuffer_;
  Buffer readback_;
  int width_ = 0, height_ = 0;
  bool read_back_ = false;
};

}  // namespace ossa::gpu
