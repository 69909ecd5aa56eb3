// ShadowMap: depth image, depth-only render pass, framebuffer, compare sampler.
#include "gpu/shadow_map.hpp"

#include "gpu/render_pass.hpp"

namespace ossa::gpu {

Status ShadowMap::create(Device& dev, PipelineCache& pipes) {
  auto img = createImage(dev, kShadowMapSize, kShadowMapSize, VK_FORMAT_D32_SFLOAT,
                         VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                         VK_IMAGE_ASPECT_DEPTH_BIT, "ossa.shadow_map");
  if (!img) return img.error();
  image_ = std::move(*img);
  OSSA_TRY(createPass(dev));
  const VkImageView view = image_.view.get();
  auto fb = createFramebuffer(dev, pass_.get(), std::span(&view, 1), {kShadowMapSize, kShadowMapSize},
                              "ossa.shadow_map.framebuffer");
  if (!fb) return fb.error();
  framebuffer_ = std::move(*fb);
  VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  si.magFilter = si.minFilter = VK_FILTER_LINEAR;
  si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  si.compareEnable = VK_TRUE;
  si.compareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
  si.maxLod = 0.0f;
  VkSampler s;
  OSSA_VK(vkCreateSampler(dev.get(), &si, nullptr, &s), "vkCreateSampler (shadow map)");
  sampler_ = Owned<VkSampler>(dev.get(), s);
  dev.name(VK_OBJECT_TYPE_SAMPLER, s, "ossa.shadow_map.sampler");
  auto set = pipes.forPass(pass_.get(), "ossa.shadow", true);
  if (!set) return set.error();
  pipelines_ = *set;
  return {};
}

Status ShadowMap::createPass(Device& dev) {
  // The map stays in its attachment layout through the pass: the recorder transitions it from
  // and to where the lit passes sample it (ShadowPass's createsImage and their reads).
  const VkImageLayout layout = layoutOf(ImageUse::depth_attachment);
  VkAttachmentDescription att = clearedAttachment(VK_FORMAT_D32_SFLOAT, VK_SAMPLE_COUNT_1_BIT,
                                                  VK_ATTACHMENT_STORE_OP_STORE, layout);
  att.initialLayout = layout;
  VkAttachmentReference ref{0, layout};
  VkSubpassDescription sub{};
  sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  sub.pDepthStencilAttachment = &ref;
  auto pass = createRenderPass(dev, std::span(&att, 1), sub, {}, "ossa.shadow_pass");
  if (!pass) return pass.error();
  pass_ = std::move(*pass);
  return {};
}

}  // namespace ossa::gpu
