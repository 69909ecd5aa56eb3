// ScenePass: every opaque or cutout DrawItem of the frame, lit and textured, into the target.
#include "gpu/pass.hpp"

namespace ossa::gpu {
namespace {

class ScenePass final : public Pass {
 public:
  PassInfo info() const override {
    return {"scene", PassAttachments::target, kInputDraws | kInputPalettes | kInputShadowMap, 0};
  }

  void record(const PassContext& ctx) const override {
    const bool cull = ctx.frame->cull_back_faces, shadows = ctx.frame->shadows;
    const PipelineKind skinned = meshPipeline(true, cull, shadows);
    const PipelineKind statics = meshPipeline(false, cull, shadows);
    const VkPipelineLayout layout = ctx.cache->layout();
    VkPipeline bound = VK_NULL_HANDLE;
    for (std::size_t i = 0; i < ctx.frame->draws.size(); ++i) {
      const DrawItem& d = ctx.frame->draws[i];
      if (d.shading.alpha_mode == AlphaMode::blend) continue;  // the blend pass's, after every opaque draw
      if (!(d.visibility & kVisibleCamera)) continue;
      const VkPipeline p = d.skinned ? ctx.pipelines->get(skinned, d.palette_layout) : ctx.pipelines->get(statics);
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

std::unique_ptr<Pass> makeScenePass() { return std::make_unique<ScenePass>(); }

}  // namespace ossa::gpu
