#pragma once
// What every render pass and framebuffer of the GPU layer is built from: the
// scene targets' colour + depth pass (pipeline_cache.cpp), the shadow map's
// depth-only pass (shadow_map.cpp), and the framebuffers of the offscreen,
// window and shadow targets.
#include <span>
#include <string>

#include "gpu/device.hpp"

namespace ossa::gpu {

/// An attachment cleared at load, stencil ignored, from an undefined layout to `final_layout`.
VkAttachmentDescription clearedAttachment(VkFormat format, VkSampleCountFlagBits samples, VkAttachmentStoreOp store,
                                          VkImageLayout final_layout);

/// A one-subpass render pass of `attachments`, named `debug_name`.
Result<Owned<VkRenderPass>> createRenderPass(const Device& dev, std::span<const VkAttachmentDescription> attachments,
                                             const VkSubpassDescription& subpass,
                                             std::span<const VkSubpassDependency> dependencies, const char* debug_name);

/// A one-layer framebuffer of `views` (in the pass's attachment order) for `pass`, named `debug_name`.
Result<Owned<VkFramebuffer>> createFramebuffer(const Device& dev, VkRenderPass pass, std::span<const VkImageView> views,
                                               VkExtent2D extent, const std::string& debug_name);

}  // namespace ossa::gpu
