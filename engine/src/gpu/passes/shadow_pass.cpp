// ShadowPass: every DrawItem's depth as the key light sees it, into the shadow
// map (its own attachment, before the target's render pass). Only when
// FrameDesc::shadows is on; ScenePass and GroundPass then sample it with PCF.
// Opaque draws are depth only; mask and blended draws alpha-test their texels
// (shadow_cutout.frag), so a cutout's transparent texels cast no shadow.
#include "gpu/pass.hpp"

namespace ossa::gpu {
namespace {

class ShadowPass final : public Pass {
 public:
  PassInfo info() const override {
    return {"shadow", PassAttachments::own, kInputDraws | kInputPalettes, kInputShadowMap};
  }

  Status prepare(const PassContext& ctx, PipelineCache& cache) const override {
    return ctx.frame->shadows ? prepareMeshDraws(ctx, cache, ctx.shadow->pipelines(), pick) : Status{};
  }

  void record(const PassContext& ctx) const override {
    if (!ctx.frame->shadows) return;
    begin(ctx);
    vkCmdBindDescriptorSets(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, ctx.cache->layout(), 0, 1, &ctx.slot->set0, 0,
                            nullptr);
    recordMeshDraws(ctx, ctx.shadow->pipelines(), pick, true);  // each draw's depth-only level (DrawItem::shadow_lod)
    vkCmdEndRenderPass(ctx.cmd);
  }

 private:
  static bool pick(const FrameDesc&, const DrawItem& d, PipelineKey& key) {
    if (!(d.visibility & kVisibleShadow)) return false;
    key = meshKey(d.skinned, d.palette_layout, false, d.shading.alpha_mode, false);  // the set makes it depth-only
    return true;
  }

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
