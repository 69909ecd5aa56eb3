// ScenePass: every opaque or cutout DrawItem of the frame, lit and textured, into the target.
#include "gpu/pass.hpp"

namespace ossa::gpu {
namespace {

class ScenePass final : public Pass {
 public:
  PassInfo info() const override {
    return {"scene", PassAttachments::target, kInputDraws | kInputPalettes | kInputShadowMap, 0};
  }

  void record(const PassContext& ctx) const override { recordMeshDraws(ctx, pick); }

 private:
  static VkPipeline pick(const PassContext& ctx, const DrawItem& d) {
    if (d.shading.alpha_mode == AlphaMode::blend) return VK_NULL_HANDLE;  // the blend pass's, after every opaque draw
    if (!(d.visibility & kVisibleCamera)) return VK_NULL_HANDLE;
    const bool cull = ctx.frame->cull_back_faces && !d.shading.double_sided;
    const PipelineKind kind = meshPipeline(d.skinned, cull, ctx.frame->shadows);
    return d.skinned ? ctx.pipelines->get(kind, d.palette_layout) : ctx.pipelines->get(kind);
  }
};

}  // namespace

std::unique_ptr<Pass> makeScenePass() { return std::make_unique<ScenePass>(); }

}  // namespace ossa::gpu
