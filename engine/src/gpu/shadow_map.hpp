#pragma once
// ShadowMap: the key light's depth image (kShadowMapSize square, D32), the
// depth-only render pass that clears and writes it (in its attachment layout
// throughout: the recorder makes the transitions ShadowPass's declarations call
// for), its framebuffer, the depth-compare sampler the lit shaders read it
// through (set 0, binding 4, which ShadowPass declares) and the shadow pipeline
// set. ShadowPass owns it, makes it in its setup() at Gpu::create (so set 0 is
// always complete) and writes it; ScenePass, BlendPass and GroundPass read it.
#include "gpu/buffers.hpp"
#include "gpu/frame_bindings.hpp"
#include "gpu/pipeline_cache.hpp"
#include "ossa/gpu/gpu.hpp"

namespace ossa::gpu {

// kShadowMapSize: ossa/gpu/gpu.hpp (the renderer picks shadow levels of detail by its texels).

class ShadowMap {
 public:
  Status create(Device& dev, PipelineCache& pipes);
  VkRenderPass pass() const { return pass_.get(); }
  VkFramebuffer framebuffer() const { return framebuffer_.get(); }
  VkImage image() const { return image_.image.get(); }
  VkImageView view() const { return image_.view.get(); }
  VkSampler sampler() const { return sampler_.get(); }
  const PipelineSet& pipelines() const { return *pipelines_; }

 private:
  Status createPass(Device& dev);
  Image image_;
  Owned<VkRenderPass> pass_;
  Owned<VkFramebuffer> framebuffer_;
  Owned<VkSampler> sampler_;
  const PipelineSet* pipelines_ = nullptr;
};

}  // namespace ossa::gpu
