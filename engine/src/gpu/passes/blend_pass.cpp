// BlendPass: the alpha-blended DrawItems (Shading::alpha_mode == blend), after
// every opaque one, in the order of FrameDesc::draws (SceneRenderer::build puts
// them back to front): depth test on, depth write off, straight alpha blending.
#include "gpu/pass.hpp"

namespace ossa::gpu {
namespace {

class BlendPass final : public Pass {
 public:
  PassInfo info() const override {
    return {"blend", PassAttachments::target, kInputDraws | kInputPalettes | kInputShadowMap, 0};
  }

  void record(const PassContext& ctx) const override {
    const bool shadows = ctx.frame->shadows;
    const VkPipelineLayout layout = ctx.cache->layout();
    VkPipeline bound = VK_NULL_HANDLE;
    for (std::size_t i = 0; i < ctx.frame->draws.size(); ++i) {
      const DrawItem& d = ctx.frame->draws[i];
      if (d.shading.alpha_mode != AlphaMode::blend || !(d.visibility & kVisibleCamera)) continue;
      const VkPipeline p = ctx.pipelines->get(blendPipeline(d.skinned, shadows), d.palette_layout);
      if (p != bound) {
        vkCmdBindPipeline(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p);
        bound = p;
      }
      const GpuTexture& tex = *ctx.textures->find(d.texture);  // checked by FrameSlots::upload
      vkCmdBindDescriptorSets(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 1, 1, &tex.set, 0, nullptr);
      recordDraw(ctx, static_cast<std::uint32_t>(i));
    }
  }
};

}  // namespace

std::unique_ptr<Pass> makeBlendPass() { return std::make_unique<BlendPass>(); }

}  // namespace ossa::gpu
