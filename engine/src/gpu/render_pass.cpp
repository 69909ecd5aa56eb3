// Render passes and framebuffers (render_pass.hpp).
#include "gpu/render_pass.hpp"

namespace ossa::gpu {

VkAttachmentDescription clearedAttachment(VkFormat format, VkSampleCountFlagBits samples, VkAttachmentStoreOp store,
                                          VkImageLayout final_layout) {
  VkAttachmentDescription a{};
  a.format = format;
  a.samples = samples;
  a.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  a.storeOp = store;
  a.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  a.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  a.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  a.finalLayout = final_layout;
  return a;
}

Result<Owned<VkRenderPass>> createRenderPass(const Device& dev, std::span<const VkAttachmentDescription> attachments,
                                             const VkSubpassDescription& subpass,
                                             std::span<const VkSubpassDependency> dependencies, const char* debug_name) {
  VkRenderPassCreateInfo ci{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  ci.attachmentCount = static_cast<std::uint32_t>(attachments.size());
  ci.pAttachments = attachments.data();
  ci.subpassCount = 1;
  ci.pSubpasses = &subpass;
  ci.dependencyCount = static_cast<std::uint32_t>(dependencies.size());
  ci.pDependencies = dependencies.data();
  VkRenderPass rp;
  OSSA_VK(vkCreateRenderPass(dev.get(), &ci, nullptr, &rp), std::string("vkCreateRenderPass (") + debug_name + ")");
  dev.name(VK_OBJECT_TYPE_RENDER_PASS, rp, debug_name);
  return Owned<VkRenderPass>(dev.get(), rp);
}

Result<Owned<VkFramebuffer>> createFramebuffer(const Device& dev, VkRenderPass pass, std::span<const VkImageView> views,
                                               VkExtent2D extent, const std::string& debug_name) {
  VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
  fi.renderPass = pass;
  fi.attachmentCount = static_cast<std::uint32_t>(views.size());
  fi.pAttachments = views.data();
  fi.width = extent.width;
  fi.height = extent.height;
  fi.layers = 1;
  VkFramebuffer fb;
  OSSA_VK(vkCreateFramebuffer(dev.get(), &fi, nullptr, &fb), "vkCreateFramebuffer (" + debug_name + ")");
  dev.name(VK_OBJECT_TYPE_FRAMEBUFFER, fb, debug_name);
  return Owned<VkFramebuffer>(dev.get(), fb);
}

}  // namespace ossa::gpu
