// ShadowPass: every DrawItem's depth as the key light sees it, into the shadow
// map (its own attachment, before the target's render pass). Only when
// FrameDesc::shadows is on; ScenePass and GroundPass then sample it with PCF.
#include "gpu/pass.hpp"

namespace ossa::gpu {
namespace {

class ShadowPass final : public Pass {
 public:
  PassInfo info() const override {
    return {"shadow", PassAttachments::own, kInputDraws | kInputPalettes, kInputShadowMap};
  }

  void record(const PassContext& ctx) const override {
    if (!ctx.frame->shadows) return;
    begin(ctx);
    const VkPipelineLayout layout = ctx.cache->layout();
    const PipelineSet& pipes = ctx.shadow->pipelines();
    vkCmdBindDescriptorSets(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 1, &ctx.slot->set0, 0, nullptr);
    for (std::size_t i = 0; i < ctx.frame->draws.size(); ++i) {
      const DrawItem& d = ctx.frame->draws[i];
      if (!(d.visibility & kVisibleShadow)) continue;
      vkCmdBindPipeline(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS,
                        d.skinned ? pipes.get(PipelineKind::shadow_skinned, d.palette_layout)
                                  : pipes.get(PipelineKind::shadow_static));
      recordDraw(ctx, static_cast<std::uint32_t>(i), true);  // the depth-only level
    }
    vkCmdEndRenderPass(ctx.cmd);
  }

 private:
  static void begin(const PassContext& ctx) {
    VkClearValue clear;
    clear.depthStencil = {1.0f, 0};
    VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    rp.renderPass = ctx.shadow->pass();
    rp.framebuffer = ctx.shadow->framebuffer();
    rp.renderArea = {{0, 0}, {kShadowMapSize, kShadowMapSize}};
    rp.clearValueCount = 1;
    rp.pClearValues = &clear;
    vkCmdBeginRenderPass(ctx.cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
    const VkViewport vp{0.0f, 0.0f, float(kShadowMapSize), float(kShadowMapSize), 0.0f, 1.0f};
    const VkRect2D scissor{{0, 0}, {kShadowMapSize, kShadowMapSize}};
    vkCmdSetViewport(ctx.cmd, 0, 1, &vp);
    vkCmdSetScissor(ctx.cmd, 0, 1, &scissor);
  }
};

}  // namespace

std::unique_ptr<Pass> makeShadowPass() { return std::make_unique<ShadowPass>(); }

}  // namespace ossa::gpu
