// ShadowMap: depth image, depth-only render pass, framebuffer, compare sampler.
#include "gpu/shadow_map.hpp"

#include "gpu/render_pass.hpp"
#include "gpu/staging_ring.hpp"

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
  return toReadOnly(dev);
}

Status ShadowMap::createPass(Device& dev) {
  const VkAttachmentDescription att = clearedAttachment(VK_FORMAT_D32_SFLOAT, VK_SAMPLE_COUNT_1_BIT,
                                                       VK_ATTACHMENT_STORE_OP_STORE,
                                                       VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
  VkSubpassDescription sub{};
  sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  sub.pDepthStencilAttachment = &ref;
  VkSubpassDependency deps[2]{};
  deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;  // the previous frame's sampling, then this frame's depth writes
  deps[0].srcStageMask = VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT;
  deps[0].dstStageMask = VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
  deps[0].srcAccessMask = VK_ACCESS_SHADER_READ_BIT;
  deps[0].dstAccessMask = VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  deps[1].srcSubpass = 0;  // the depth writes, then the lit passes' sampling
  deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
  deps[1].srcStageMask = VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
  deps[1].dstStageMask = VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT;
  deps[1].srcAccessMask = VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  deps[1].dstAccessMask = VK_ACCESS_SHADER_READ_BIT;
  auto pass = createRenderPass(dev, std::span(&att, 1), sub, deps, "ossa.shadow_pass");
  if (!pass) return pass.error();
  pass_ = std::move(*pass);
  return {};
}

Status ShadowMap::toReadOnly(Device& dev) {
  auto cmd = dev.uploads().commands();  // runs with the first upload batch, before any frame
  if (!cmd) return cmd.error();
  imageBarrier(*cmd, image_.image.get(), {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, 0, 1},
               {VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, 0, VK_ACCESS_SHADER_READ_BIT,
                VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT});
  return {};
}

}  // namespace ossa::gpu
