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

  void record(const PassContext& ctx) const override { recordMeshDraws(ctx, pick); }

 private:
  static VkPipeline pick(const PassContext& ctx, const DrawItem& d) {
    if (d.shading.alpha_mode != AlphaMode::blend || !(d.visibility & kVisibleCamera)) return VK_NULL_HANDLE;
    return ctx.pipelines->get(blendPipeline(d.skinned, ctx.frame->shadows), d.palette_layout);
  }
};

}  // namespace

std::unique_ptr<Pass> makeBlendPass() { return std::make_unique<BlendPass>(); }

}  // namespace ossa::gpu
